#include "planner/grouping.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

double JaccardDistance(const std::vector<Contact>& a, const std::vector<Contact>& b) {
  std::set<std::string> la, lb;
  for (const Contact& c : a) la.insert(c.link);
  for (const Contact& c : b) lb.insert(c.link);
  if (la.empty() && lb.empty()) return 0.0;
  int common = 0;
  for (const std::string& l : la) common += lb.count(l) ? 1 : 0;
  const int all = static_cast<int>(la.size() + lb.size()) - common;
  return 1.0 - static_cast<double>(common) / all;
}

using Cell = std::tuple<long, long, long>;

Cell CellOf(const Eigen::Vector3d& p, double size) {
  return {static_cast<long>(std::floor(p.x() / size)), static_cast<long>(std::floor(p.y() / size)),
          static_cast<long>(std::floor(p.z() / size))};
}

// D of two one-hand grasps given as palm pose, joints and contacts
double HandDistance(const Eigen::Vector3d& pa, const Eigen::Quaterniond& qa,
                    const Eigen::VectorXd& ja, const std::vector<Contact>& ca,
                    const Eigen::Vector3d& pb, const Eigen::Quaterniond& qb,
                    const Eigen::VectorXd& jb, const std::vector<Contact>& cb, double L) {
  if (ja.size() != jb.size())
    throw InputError("grasp distance: joint vectors differ in size (" +
                     std::to_string(ja.size()) + " and " + std::to_string(jb.size()) + ")");
  const double dp = (pa - pb).norm();
  const double theta = qa.normalized().angularDistance(qb.normalized());
  const double dq =
      ja.size() ? std::sqrt((ja - jb).squaredNorm() / static_cast<double>(ja.size())) : 0.0;
  const double rot = L * theta, joints = 0.5 * L * dq, links = L * JaccardDistance(ca, cb);
  return std::sqrt(dp * dp + rot * rot + joints * joints + links * links);
}

}  // namespace

double GraspDistance(const GraspResult& a, const GraspResult& b, double hand_length_m) {
  if (a.pair && b.pair) {
    // two-hand grasps: the larger of the two hands' distances
    const HandGrasp& a1 = a.pair->first;
    const HandGrasp& b1 = b.pair->first;
    const HandGrasp& a2 = a.pair->second;
    const HandGrasp& b2 = b.pair->second;
    return std::max(HandDistance(a1.p_WH, a1.q_WH, a1.joints, a1.contacts, b1.p_WH, b1.q_WH,
                                 b1.joints, b1.contacts, hand_length_m),
                    HandDistance(a2.p_WH, a2.q_WH, a2.joints, a2.contacts, b2.p_WH, b2.q_WH,
                                 b2.joints, b2.contacts, hand_length_m));
  }
  return HandDistance(a.p_WH, a.q_WH, a.joints, a.contacts, b.p_WH, b.q_WH, b.joints, b.contacts,
                      hand_length_m);
}

void GroupGrasps(std::vector<GraspResult>& ranked, double hand_length_m, double distance_m) {
  if (!(distance_m > 0))
    throw InputError("grouping: the group distance must be > 0 m (was " +
                     std::to_string(distance_m) + ")");
  // leaders by palm-position cell: D >= dp, so only leaders in the 27 cells around a grasp's
  // cell (cell size = the distance) can be within the distance
  std::map<Cell, std::vector<int>> leaders_in;
  std::vector<int> leader_of_group;  // index into ranked, per group - 1
  std::vector<int> size;
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    GraspResult& g = ranked[i];
    g.group = g.group_size = 0;
    if (!g.usable()) continue;
    const auto [cx, cy, cz] = CellOf(g.p_WH, distance_m);
    int best = 0;  // the group with the best-ranked leader within the distance
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = leaders_in.find({cx + dx, cy + dy, cz + dz});
          if (it == leaders_in.end()) continue;
          for (int group : it->second) {
            if (best && group >= best) break;  // groups are stored in increasing order
            if (GraspDistance(ranked[leader_of_group[group - 1]], g, hand_length_m) < distance_m)
              best = group;
          }
        }
    if (best) {
      g.group = best;
      ++size[best - 1];
    } else {
      leader_of_group.push_back(static_cast<int>(i));
      size.push_back(1);
      g.group = static_cast<int>(leader_of_group.size());
      leaders_in[{cx, cy, cz}].push_back(g.group);
    }
  }
  for (GraspResult& g : ranked)
    if (g.group) g.group_size = size[g.group - 1];
}

std::vector<int> GroupLeaders(const std::vector<GraspResult>& ranked, int n) {
  std::vector<int> out;
  int next = 1;
  for (std::size_t i = 0; i < ranked.size() && static_cast<int>(out.size()) < n; ++i)
    if (ranked[i].group == next) {
      out.push_back(static_cast<int>(i));
      ++next;
    }
  return out;
}

int CountGroups(const std::vector<GraspResult>& grouped) {
  int groups = 0;
  for (const GraspResult& g : grouped) groups = std::max(groups, g.group);
  return groups;
}

}  // namespace graspsim::planner
