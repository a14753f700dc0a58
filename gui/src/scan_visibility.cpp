#include "mapstation/gui/scan_visibility.hpp"

namespace mapstation::gui {

void ScanVisibility::setShown(session::ScanId id, bool shown) {
  if (shown) {
    hidden.erase(id);
  } else {
    hidden.insert(id);
  }
}

void ScanVisibility::isolate(const session::Session& session, session::ScanId id) {
  hidden.clear();
  for (const auto& scan : session.scans) {
    if (scan.id != id) hidden.insert(scan.id);
  }
}

bool ScanVisibility::isolated(const session::Session& session, session::ScanId id) const {
  if (!shown(id) || session.findScan(id) == nullptr) return false;
  for (const auto& scan : session.scans) {
    if (scan.id != id && shown(scan.id)) return false;
  }
  return true;
}

std::size_t ScanVisibility::hiddenCount(const session::Session& session) const {
  std::size_t n = 0;
  for (const auto& scan : session.scans) n += hidden.count(scan.id);
  return n;
}

}  // namespace mapstation::gui
