// Every element type of the engine, one line each: the order the model's elements are
// lowered in, which is the order their links are summed in (a new type goes last, so the
// sums of the types before it stay what they were).

#include <algorithm>
#include <numeric>

#include "../detail/elements.hpp"

namespace bridgepound::integrate::detail {

void lower_elements(const model::Model& m, Lowering& out) {
  out.elements.reserve(out.elements.size() + m.ground_springs.size() + m.ground_dashpots.size() + m.gaps.size() +
                       m.impacts.size() + m.springs.size() + m.cables.size() + m.plastic_springs.size());
  for (std::size_t i = 0; i < m.ground_springs.size(); ++i) lower_ground_spring(m.ground_springs[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.ground_dashpots.size(); ++i) lower_ground_dashpot(m.ground_dashpots[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.gaps.size(); ++i) lower_gap_spring(m.gaps[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.impacts.size(); ++i) lower_impact_pair(m.impacts[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.springs.size(); ++i) lower_spring_dashpot(m.springs[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.cables.size(); ++i) lower_cable(m.cables[i], static_cast<int>(i), out);
  for (std::size_t i = 0; i < m.plastic_springs.size(); ++i)
    lower_elastoplastic_spring(m.plastic_springs[i], static_cast<int>(i), out);
  out.finish();
}

void Lowering::finish() {
  std::vector<int> order(elements.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return elements[a].rank < elements[b].rank; });
  switches.clear();
  for (const int e : order) {
    LoweredElement& el = elements[static_cast<std::size_t>(e)];
    el.first_bit = static_cast<int>(switches.size());
    for (SwitchDef d : el.own) {
      d.element = e;
      d.first_bit = el.first_bit, d.bits = el.bits;
      switches.push_back(d);
    }
  }
}

}  // namespace bridgepound::integrate::detail
