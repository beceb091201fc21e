#include "sim/image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/bitmap_font.h"
#include "sim/error.h"

namespace graspsim::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh empty folder for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("graspsim_image_test_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  int count() const {
    return static_cast<int>(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

// An image where every pixel differs from its neighbours in every channel.
Image Pattern(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      image.set(x, y, {static_cast<std::uint8_t>(x * 7 + y), static_cast<std::uint8_t>(y * 13 + x),
                       static_cast<std::uint8_t>((x * y) % 251)});
    }
  }
  return image;
}

TEST(Image, StartsFilledWithTheGivenColour) {
  const Image image(3, 2, {10, 20, 30});
  EXPECT_EQ(image.width(), 3);
  EXPECT_EQ(image.height(), 2);
  EXPECT_EQ(image.bytes().size(), 18u);
  EXPECT_EQ(image.at(2, 1), (Rgb8{10, 20, 30}));
}

TEST(Image, RejectsSizesOutsideTheLimitsNamingThem) {
  EXPECT_THAT([] { Image(0, 5); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("(was 0 x 5)")));
  EXPECT_THROW(Image(5, kMaxImageSide + 1), InputError);
}

TEST(Image, AtOutsideThrowsButSetOutsideIsClipped) {
  Image image(2, 2);
  EXPECT_THROW(image.at(2, 0), InputError);
  image.set(-1, 0, {0, 0, 0});
  image.set(5, 5, {0, 0, 0});
  EXPECT_EQ(image, Image(2, 2));
}

TEST(Image, BlitCopiesTheOverlapOnly) {
  Image canvas(4, 4, {0, 0, 0});
  canvas.Blit(Image(3, 3, {200, 100, 50}), 2, -1);
  EXPECT_EQ(canvas.at(2, 0), (Rgb8{200, 100, 50}));
  EXPECT_EQ(canvas.at(3, 1), (Rgb8{200, 100, 50}));
  EXPECT_EQ(canvas.at(1, 0), (Rgb8{0, 0, 0}));
  EXPECT_EQ(canvas.at(2, 2), (Rgb8{0, 0, 0}));
}

TEST(Image, BlendMixesByCoverage) {
  Image image(1, 1, {0, 0, 0});
  image.blend(0, 0, {200, 100, 255}, 0.5f);
  EXPECT_EQ(image.at(0, 0), (Rgb8{100, 50, 128}));
}

TEST(Png, WriteThenReadGivesTheSameImage) {
  TempDir dir;
  const Image image = Pattern(37, 23);
  const std::string path = (dir.path() / "pattern.png").string();
  WritePng(image, path);
  EXPECT_EQ(ReadPng(path), image);
  EXPECT_EQ(dir.count(), 1) << "no temporary file is left next to the output";
}

TEST(Png, WritingTwiceReplacesTheFileWhole) {
  TempDir dir;
  const std::string path = (dir.path() / "out.png").string();
  WritePng(Pattern(64, 64), path);
  WritePng(Image(5, 4, {1, 2, 3}), path);
  EXPECT_EQ(ReadPng(path), Image(5, 4, {1, 2, 3}));
  EXPECT_EQ(dir.count(), 1);
}

TEST(Png, WritingIntoAMissingFolderThrowsAndLeavesNoFile) {
  TempDir dir;
  const std::string path = (dir.path() / "missing" / "out.png").string();
  EXPECT_THAT([&] { WritePng(Pattern(8, 8), path); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr(path + ": cannot write (No such file or directory")));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(dir.count(), 0);
}

TEST(Png, AFailedRenameRemovesTheTemporaryFile) {
  TempDir dir;
  // the target is a non-empty folder: the PNG is written completely, then the rename fails
  const fs::path target = dir.path() / "taken.png";
  fs::create_directories(target / "inside");
  EXPECT_THAT([&] { WritePng(Pattern(8, 8), target.string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cannot replace the file")));
  EXPECT_EQ(dir.count(), 1) << "only the folder that was there before";
  EXPECT_TRUE(fs::is_directory(target));
}

TEST(Png, WritingAnEmptyImageThrows) {
  TempDir dir;
  EXPECT_THROW(WritePng(Image(), (dir.path() / "empty.png").string()), InputError);
  EXPECT_EQ(dir.count(), 0);
}

TEST(Png, ReadingAFileThatIsNotAPngNamesTheFile) {
  TempDir dir;
  const std::string path = (dir.path() / "fake.png").string();
  std::ofstream(path) << "not a png at all";
  EXPECT_THAT([&] { ReadPng(path); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(path + ": cannot read PNG")));
  EXPECT_THROW(ReadPng((dir.path() / "absent.png").string()), InputError);
}

TEST(BitmapFont, WidthCountsGlyphCellsWithoutTheTrailingSpace) {
  EXPECT_EQ(TextWidth("", 1), 0);
  EXPECT_EQ(TextWidth("a", 1), 5);
  EXPECT_EQ(TextWidth("ab", 1), 11);
  EXPECT_EQ(TextWidth("ab", 3), 33);
  EXPECT_EQ(TextWidth("abc\nd", 1), 17);
  EXPECT_EQ(TextHeight("x", 2), 18);
  EXPECT_EQ(TextHeight("x\ny", 1), kFontLineHeight + kFontHeight);
}

TEST(BitmapFont, DrawsInkOnlyInsideTheTextBox) {
  Image image(60, 30, {255, 255, 255});
  const std::string text = "Eps=0.25";
  DrawText(image, 3, 4, text, {0, 0, 0}, 1);
  int ink = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) == Rgb8{255, 255, 255}) continue;
      ++ink;
      EXPECT_GE(x, 3);
      EXPECT_LT(x, 3 + TextWidth(text));
      EXPECT_GE(y, 4);
      EXPECT_LT(y, 4 + TextHeight(text));
    }
  }
  EXPECT_GT(ink, 40);
}

TEST(BitmapFont, DistinctCharactersHaveDistinctGlyphs) {
  const std::string chars =
      "!\"#$%&'()*+,-./0123456789:;<=>?@ABCDEFGHIJKLMNOPQRSTUVWXYZ[\\]^_`abcdefghijklmnopqrstuvwxyz{|}~";
  std::vector<Image> glyphs;
  for (char c : chars) {
    Image image(5, kFontHeight, {255, 255, 255});
    DrawText(image, 0, 0, std::string(1, c), {0, 0, 0});
    EXPECT_NE(image, Image(5, kFontHeight, {255, 255, 255})) << "blank glyph for " << c;
    for (std::size_t i = 0; i < glyphs.size(); ++i) {
      EXPECT_NE(image, glyphs[i]) << c << " looks like " << chars[i];
    }
    glyphs.push_back(image);
  }
}

TEST(BitmapFont, UnprintableCharactersDrawAsQuestionMarks) {
  Image a(5, kFontHeight), b(5, kFontHeight);
  DrawText(a, 0, 0, "\x01", {0, 0, 0});
  DrawText(b, 0, 0, "?", {0, 0, 0});
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace graspsim::sim
