#include "mapstation/gui/panel_state.hpp"

#include <algorithm>

namespace mapstation::gui {

void PanelState::addLog(LogLevel level, std::string text) {
  log.push_back({level, std::move(text)});
  while (log.size() > 500) log.pop_front();
}

void rememberRecent(PanelState& state, const std::string& folder) {
  auto& r = state.recent;
  r.erase(std::remove(r.begin(), r.end(), folder), r.end());
  r.insert(r.begin(), folder);
  if (r.size() > 8) r.resize(8);
}

}  // namespace mapstation::gui
