// The material's regime changes along a run (integrator.hpp EventLog): core, filled by the integrators.
#include "mgd/integrate/integrator.hpp"

#include <utility>

namespace mgd {

void EventLog::add(double t, std::size_t seg, std::string name) {
  if (events.size() >= kMaxListed) {
    ++unlisted;
    return;
  }
  events.push_back({t, std::move(name), seg});
}

void EventLog::observe(double t, std::size_t seg, bool flowing, bool melted) {
  if (melted != melted_) add(t, seg, melted ? "melt" : "solidify");
  melted_ = melted;
  if (melted) return;  // no flow surface while melted
  if (flowing && !flowing_) add(t, seg, yielded_ ? "re-yield" : "yield onset");
  if (!flowing && flowing_) add(t, seg, "unloading");
  if (flowing) yielded_ = true;
  flowing_ = flowing;
}

}  // namespace mgd
