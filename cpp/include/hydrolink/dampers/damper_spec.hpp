// Which damper a strut has, as data (DamperSpec), and the one factory that turns it into a
// Damper: the presets and any model built from a design go through make_damper().
#pragma once

#include <memory>
#include <string>

#include "hydrolink/core/params.hpp"
#include "hydrolink/dampers/damper.hpp"
#include "hydrolink/dampers/multistage_damper.hpp"
#include "hydrolink/dampers/table_damper.hpp"

namespace hydrolink {

enum class DamperKind : int {
  kFixed = 0,       // the fixed orifice of StrutParams::orifice_area (eq 2.44)
  kMultiStage = 1,  // the multi-stage valve of Sec. 5.2, with DamperSpec::multistage
  kTable = 2,       // a measured force-velocity curve, DamperSpec::table (table_damper.hpp)
};

struct DamperSpec {
  DamperKind kind{DamperKind::kFixed};
  MultiStageParams multistage{};
  TableDamperParams table{};
};

const char* damper_kind_name(DamperKind kind);  // "fixed", "multistage", "table"

// The damper of a strut named `name` ("left", "FL"): validates what it uses and throws
// std::invalid_argument naming the field (damper[name].stage1_area, damper[name].velocity[2],
// damper[name] for an unknown kind). A table maps to the valve through strut.head_area.
std::shared_ptr<const Damper> make_damper(const DamperSpec& spec, const StrutParams& strut, const std::string& name);

}  // namespace hydrolink
