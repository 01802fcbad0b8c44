#pragma once
// What a person watching the fleet sees: a full-screen frame redrawn in place (cursor home, each
// line cleared to its end, the rest of the screen cleared), and one plain line for logs.
//
// The map has one character per cell: '#' obstacle, '.' free and in no plan, a robot's colour
// where its plan holds the cell (solid once all four mini-cells are driven, a dim dot before),
// and each robot's id in base 36 where it is now. The colours are io::robotColour's, so the
// terminal and report.svg agree.

#include <string>

#include "dodge/monitor/fleet_view.hpp"

namespace dodge::monitor {

struct TerminalStyle {
  int columns = 100;   // the terminal's size; a map that does not fit is left out
  int rows = 40;
  bool colour = true;  // 24-bit ANSI colours; false: plain characters ('+' driven, ':' planned)
};

// The frame: a header (mission, coverage, overlap, ratio, replicas, elapsed), the map when it
// fits in style.columns x (style.rows - robots - 4), one line per robot (id, alive, state,
// cells, progress bar and percentage of its route), and a line of rejected messages and restarts.
std::string renderFrame(const FleetView& view, Clock::time_point now, const TerminalStyle& style = {});

// One line without escape codes, e.g.
//   coverage 45.2%  robots 4/4 alive  planned 4/4  overlap 0  ratio 1.08  replicas agree
std::string statusLine(const FleetView& view, Clock::time_point now);

// "[#####.....] 45%": covered / length in `width` characters; the percentage is rounded down,
// so 100% means the whole route.
std::string progressBar(std::uint64_t covered, std::uint64_t length, int width = 10);

// A robot id in base 36 (0-9, then a-z); '?' outside 0..35.
char baseThirtySix(int id);

}  // namespace dodge::monitor
