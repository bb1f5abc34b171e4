#include "eval/matching.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plants/organ_axis.h"

namespace pb::eval {

std::vector<int> SolveAssignment(const std::vector<std::vector<double>>& cost) {
  const int rows = int(cost.size());
  if (rows == 0) return {};
  const int cols = int(cost[0].size());
  if (cols == 0) return std::vector<int>(rows, -1);
  // The potential method below needs rows <= cols; solve the transpose otherwise.
  if (rows > cols) {
    std::vector<std::vector<double>> t(cols, std::vector<double>(rows));
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) t[j][i] = cost[i][j];
    const std::vector<int> col_to_row = SolveAssignment(t);
    std::vector<int> row_to_col(rows, -1);
    for (int j = 0; j < cols; ++j)
      if (col_to_row[j] >= 0) row_to_col[col_to_row[j]] = j;
    return row_to_col;
  }
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based arrays: u, v potentials; p[j] = row assigned to column j.
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<int> p(cols + 1, 0), way(cols + 1, 0);
  for (int i = 1; i <= rows; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(cols + 1, inf);
    std::vector<char> used(cols + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(rows, -1);
  for (int j = 1; j <= cols; ++j)
    if (p[j] > 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

CutMatching MatchCuts(const std::vector<agronomy::Cut>& truth,
                      const std::vector<agronomy::Cut>& pred, double gate) {
  CutMatching out;
  const size_t nt = truth.size(), np = pred.size();
  if (nt > 0 && np > 0) {
    // Pairs beyond the gate cost more than any set of gated pairs together,
    // so the solver first maximises the number of gated pairs.
    const double big = gate * double(nt + np + 1) + 1.0;
    std::vector<std::vector<double>> cost(nt, std::vector<double>(np));
    for (size_t i = 0; i < nt; ++i)
      for (size_t j = 0; j < np; ++j) {
        const double d = (truth[i].position - pred[j].position).norm();
        cost[i][j] = d <= gate ? d : big;
      }
    const std::vector<int> assign = SolveAssignment(cost);
    std::vector<char> pred_used(np, false);
    for (size_t i = 0; i < nt; ++i) {
      const int j = assign[i];
      if (j < 0 || cost[i][j] >= big) {
        out.missed_truth.push_back(int(i));
        continue;
      }
      pred_used[j] = true;
      CutMatch m;
      m.truth = int(i);
      m.pred = j;
      const Vec3 e = pred[j].position - truth[i].position;
      m.distance = e.norm();
      const Vec3 axis = truth[i].axis.norm() > 0 ? Vec3(truth[i].axis.normalized()) : Vec3::UnitZ();
      m.along = std::abs(e.dot(axis));
      m.perpendicular = (e - e.dot(axis) * axis).norm();
      out.matches.push_back(m);
    }
    for (size_t j = 0; j < np; ++j)
      if (!pred_used[j]) out.false_pred.push_back(int(j));
  } else {
    for (size_t i = 0; i < nt; ++i) out.missed_truth.push_back(int(i));
    for (size_t j = 0; j < np; ++j) out.false_pred.push_back(int(j));
  }
  return out;
}

bool InsideValidInterval(const plants::Organ& organ, const agronomy::Cut& cut, const Vec3& p,
                         double tolerance) {
  if (organ.skeleton.size() < 2) return false;
  const plants::OrganProjection at = plants::ProjectOntoOrgan(organ, p);
  // Projection rounding (1e-9 m) must not put a cut on its interval's end outside it.
  constexpr double kSlack = 1e-9;
  return at.s >= cut.valid_s0 - kSlack && at.s <= cut.valid_s1 + kSlack && at.distance <= at.radius + tolerance;
}

}  // namespace pb::eval
