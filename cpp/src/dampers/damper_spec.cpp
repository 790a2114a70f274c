#include "hydrolink/dampers/damper_spec.hpp"

#include <stdexcept>

#include "hydrolink/dampers/fixed_orifice.hpp"

namespace hydrolink {

const char* damper_kind_name(DamperKind kind) {
  switch (kind) {
    case DamperKind::kFixed: return "fixed";
    case DamperKind::kMultiStage: return "multistage";
    case DamperKind::kTable: return "table";
  }
  return "unknown";
}

std::shared_ptr<const Damper> make_damper(const DamperSpec& spec, const StrutParams& strut, const std::string& name) {
  const std::string field = "damper[" + name + "]";
  switch (spec.kind) {
    case DamperKind::kFixed: return std::make_shared<FixedOrifice>(strut.orifice_area, "orifice_area[" + name + "]");
    case DamperKind::kMultiStage: return std::make_shared<MultiStageDamper>(spec.multistage, field);
    case DamperKind::kTable: return std::make_shared<TableDamper>(spec.table, strut.head_area, field);
  }
  detail::throw_invalid(field + ".kind", static_cast<int>(spec.kind), "0 (fixed), 1 (multistage) or 2 (table)");
}

}  // namespace hydrolink
