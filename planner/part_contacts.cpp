// Stage 4 of a sample: one contact per link that touches the part.
#include "planner/plan_stages.h"

namespace graspsim::planner {

std::vector<Contact> PartContacts(const PlanModel& m, const sim::CollisionWorld& world,
                                  const std::vector<Eigen::Isometry3d>& X_WL, double distance) {
  std::vector<Contact> contacts;
  for (int l = 0; l < m.hand.num_links(); ++l) {
    std::optional<sim::ShapeMeshContact> best;
    for (int i : m.shapes_of_link[l]) {
      const auto c = world.Closest(*m.shapes[i].shape, X_WL[l] * m.shapes[i].X_LS, 0, distance);
      if (c && (!best || c->distance < best->distance)) best = c;
    }
    if (!best) continue;
    Contact c;
    c.p_W = best->p_WM;
    // the normal the part pushes the link along: at a face the face's, at an edge or a vertex
    // the direction to the link's core (what a contact solver, and a real finger, get there),
    // not the mean of the faces around it (up to 45 deg off at a box's edge)
    c.n_W = -best->n_push_W;
    c.link = m.hand.links()[l].name;
    contacts.push_back(std::move(c));
  }
  return contacts;
}

}  // namespace graspsim::planner
