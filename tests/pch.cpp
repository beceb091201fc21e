// The precompiled headers shared by every test executable live in this library.
