// A suspension's hydraulics as data: a netlist of circuits. Each circuit is one gas
// accumulator and a tree of strut chambers hanging from it, every chamber joined to its
// parent (another chamber, or the accumulator) by a link: an orifice (a Damper) or a
// laminar pipe. Chambers in no circuit are vented to atmosphere. The thesis' unconnected
// (Fig 2.2) and roll-plane interconnected (Fig 2.6) suspensions are two such netlists.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hydrolink/dampers/damper.hpp"
#include "hydrolink/core/params.hpp"

namespace hydrolink {

enum class ChamberKind : int { kHead = 0, kRod = 1 };  // chamber II (A_2), chamber I (A_1)

struct ChamberRef {
  int strut{0};
  ChamberKind kind{ChamberKind::kHead};
};

enum class LinkKind : int { kOrifice = 0, kPipe = 1 };

struct Link {
  LinkKind kind{LinkKind::kOrifice};
  int damper{-1};        // index into Netlist::dampers, for an orifice
  PipeParams pipe{};     // for a pipe
};

struct CircuitNode {
  ChamberRef chamber{};
  int parent{-1};        // index of the parent node in the same circuit; -1 = the accumulator
  Link link{};           // the link from this chamber to its parent
};

struct Circuit {
  double gas_volume{0.0};     // m^3, accumulator gas volume at design height (v_0)
  double gas_pressure{0.0};   // Pa abs, its pressure at design height (p_0)
  std::vector<CircuitNode> nodes;  // parents before children
};

struct Netlist {
  std::string name;
  std::vector<Circuit> circuits;
  std::vector<std::shared_ptr<const Damper>> dampers;
};

using StrutDampers = std::array<std::shared_ptr<const Damper>, 2>;

// Each strut's damper: the given ones, or fixed orifices of the struts' orifice_area.
StrutDampers fixed_orifices(const std::array<StrutParams, 2>& struts);

// Fig 2.2: chamber II of each strut -> its damper -> its own accumulator; chamber I vented.
Netlist unconnected_netlist(const std::array<StrutParams, 2>& struts);
Netlist unconnected_netlist(const std::array<StrutParams, 2>& struts, const StrutDampers& dampers);

// Fig 2.6: II_l -> damper_l -> accumulator III_l, with I_r piped to II_l; and the mirror
// circuit II_r -> damper_r -> III_r with I_l piped to II_r (eqs 2.37-2.50).
Netlist roll_interconnected_netlist(const std::array<StrutParams, 2>& struts, const PipeParams& pipe);
Netlist roll_interconnected_netlist(const std::array<StrutParams, 2>& struts, const PipeParams& pipe,
                                    const StrutDampers& dampers);

// Any number of struts, each with its own accumulator circuit (chamber II -> its damper ->
// its accumulator); partner[s] >= 0 pipes chamber I of strut partner[s] to chamber II of
// strut s (the thesis' interconnection, eq 2.38), -1 leaves strut s's chamber I vented.
// The full vehicle's layouts are such netlists: roll (FL-FR, RL-RR), pitch (FL-RL, FR-RR),
// X (FL-RR, FR-RL). Throws std::invalid_argument for a partner that does not exist.
Netlist paired_netlist(const std::string& name, const std::vector<StrutParams>& struts, const std::vector<int>& partner,
                       const PipeParams& pipe, const std::vector<std::shared_ptr<const Damper>>& dampers);

}  // namespace hydrolink
