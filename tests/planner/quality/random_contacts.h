#pragma once
// Seeded random grasps for the quality tests and benchmark: contacts on an ellipsoid (semi-axes
// 6 x 4 x 2.5 cm about the origin) with inward normals, torque origin at the centre and
// torque_scale = r_max = the largest semi-axis.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "planner/quality/contact.h"
#include "planner/quality/quality.h"

namespace graspsim::planner::testing {

inline const Eigen::Vector3d kEllipsoidAxes{0.06, 0.04, 0.025};

/// num_contacts contacts drawn from the generator: uniform directions mapped onto the ellipsoid.
inline std::vector<Contact> RandomEllipsoidContacts(int num_contacts, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Contact> contacts;
  for (int i = 0; i < num_contacts; ++i) {
    Eigen::Vector3d u(gauss(rng), gauss(rng), gauss(rng));
    u.normalize();
    Contact c;
    c.p_W = u.cwiseProduct(kEllipsoidAxes);
    c.n_W = -u.cwiseQuotient(kEllipsoidAxes.cwiseProduct(kEllipsoidAxes)).normalized();
    c.link = "link" + std::to_string(i);
    contacts.push_back(c);
  }
  return contacts;
}

/// Random grasp number `index` of a reproducible sequence: 3..12 contacts (own seed per index).
inline std::vector<Contact> RandomGrasp(int index, int min_contacts = 3, int max_contacts = 12) {
  std::mt19937_64 rng(0x9e3779b97f4a7c15ULL + static_cast<unsigned long long>(index));
  std::uniform_int_distribution<int> count(min_contacts, max_contacts);
  return RandomEllipsoidContacts(count(rng), rng);
}

/// The parameters that go with RandomGrasp: mu 0.5, 8 edges, r = r_max of the ellipsoid.
inline QualityParams RandomGraspParams() {
  QualityParams params;
  params.torque_origin = Eigen::Vector3d::Zero();
  params.torque_scale = kEllipsoidAxes.maxCoeff();
  return params;
}

}  // namespace graspsim::planner::testing
