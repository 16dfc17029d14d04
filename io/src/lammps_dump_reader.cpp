#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "delam/common/error.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/io/text_scan.hpp"

namespace delam::io {

int column_index(const DumpFrame& frame, std::string_view name) {
  for (std::size_t c = 0; c < frame.columns.size(); ++c)
    if (frame.columns[c] == name) return static_cast<int>(c);
  return -1;
}

std::vector<DumpFrame> read_dump(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open LAMMPS dump file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> f;
  std::vector<DumpFrame> frames;
  auto fail = [&](std::string_view why) { throw InputError(file, cur.line_number(), why); };
  auto need = [&](std::string_view what) {
    if (!cur.next(line)) fail(fmt::format("file ends before {} (truncated frame)", what));
  };
  while (cur.next(line)) {
    if (trim(line).empty()) continue;
    if (trim(line) != "ITEM: TIMESTEP") fail(fmt::format("expected \"ITEM: TIMESTEP\", found \"{}\"", trim(line)));
    DumpFrame fr;
    need("the timestep");
    if (!parse_int(trim(line), fr.timestep)) fail("bad timestep");
    need("ITEM: NUMBER OF ATOMS");
    if (trim(line) != "ITEM: NUMBER OF ATOMS") fail("expected \"ITEM: NUMBER OF ATOMS\"");
    need("the atom count");
    std::int64_t n = 0;
    if (!parse_int(trim(line), n) || n < 0) fail("bad atom count");
    need("ITEM: BOX BOUNDS");
    split_fields(line, f);
    if (f.size() < 3 || f[0] != "ITEM:" || f[1] != "BOX" || f[2] != "BOUNDS") fail("expected \"ITEM: BOX BOUNDS\"");
    std::size_t flag0 = 3;
    const bool triclinic = f.size() > 3 && f[3] == "xy";
    if (triclinic) flag0 = 6;
    for (int d = 0; d < 3; ++d)
      if (flag0 + d < f.size()) fr.box.flags[d] = std::string(f[flag0 + d]);
    double lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      need("the box bounds");
      split_fields(line, f);
      if (f.size() < 2 || !parse_double(f[0], lo[d]) || !parse_double(f[1], hi[d])) fail("bad box bounds");
    }
    fr.box.lo = {lo[0], lo[1], lo[2]};
    fr.box.hi = {hi[0], hi[1], hi[2]};
    need("ITEM: ATOMS");
    split_fields(line, f);
    if (f.size() < 2 || f[0] != "ITEM:" || f[1] != "ATOMS") fail("expected \"ITEM: ATOMS ...\"");
    int id_col = -1;
    std::vector<std::string> names;
    for (std::size_t k = 2; k < f.size(); ++k) names.emplace_back(f[k]);
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == "id") id_col = static_cast<int>(k);
    if (id_col < 0) fail("dump has no id column");
    for (std::size_t k = 0; k < names.size(); ++k)
      if (static_cast<int>(k) != id_col) fr.columns.push_back(names[k]);
    const std::size_t nc = names.size();
    fr.ids.reserve(static_cast<std::size_t>(n));
    fr.values.reserve(static_cast<std::size_t>(n) * (nc - 1));
    for (std::int64_t a = 0; a < n; ++a) {
      need(fmt::format("atom {} of {}", a + 1, n));
      split_fields(line, f);
      if (f.size() != nc) fail(fmt::format("expected {} columns, found {}", nc, f.size()));
      for (std::size_t k = 0; k < nc; ++k) {
        if (static_cast<int>(k) == id_col) {
          std::int64_t id;
          if (!parse_int(f[k], id)) fail(fmt::format("bad atom id \"{}\"", f[k]));
          fr.ids.push_back(id);
        } else {
          double v;
          if (!parse_double(f[k], v)) fail(fmt::format("bad number \"{}\" in column {}", f[k], names[k]));
          fr.values.push_back(v);
        }
      }
    }
    frames.push_back(std::move(fr));
  }
  if (frames.empty()) throw InputError(file, 0, "no frames in dump file");
  return frames;
}

}  // namespace delam::io
