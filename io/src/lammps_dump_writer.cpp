#include <fmt/format.h>

#include <algorithm>

#include "delam/common/format.hpp"
#include "delam/io/lammps_dump.hpp"

namespace delam::io {

void append_dump_frame(std::string& out, const DumpFrame& f) {
  fmt::memory_buffer b;
  auto put = [&]<class... A>(fmt::format_string<A...> fs, A&&... args) {
    append(b, fs, std::forward<A>(args)...);
  };
  put("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", f.timestep, f.ids.size());
  if (f.box.triclinic) {
    // LAMMPS prints the bounding box of the parallelepiped plus the tilt factors.
    const double xy = f.box.xy, xz = f.box.xz, yz = f.box.yz;
    put("ITEM: BOX BOUNDS xy xz yz {} {} {}\n", f.box.flags[0], f.box.flags[1], f.box.flags[2]);
    put("{} {} {}\n", f.box.lo.x + std::min({0.0, xy, xz, xy + xz}),
        f.box.hi.x + std::max({0.0, xy, xz, xy + xz}), xy);
    put("{} {} {}\n", f.box.lo.y + std::min(0.0, yz), f.box.hi.y + std::max(0.0, yz), xz);
    put("{} {} {}\n", f.box.lo.z, f.box.hi.z, yz);
  } else {
    put("ITEM: BOX BOUNDS {} {} {}\n", f.box.flags[0], f.box.flags[1], f.box.flags[2]);
    put("{} {}\n{} {}\n{} {}\n", f.box.lo.x, f.box.hi.x, f.box.lo.y, f.box.hi.y, f.box.lo.z,
        f.box.hi.z);
  }
  put("ITEM: ATOMS id");
  for (const auto& c : f.columns) put(" {}", c);
  put("\n");
  const std::size_t nc = f.columns.size();
  for (std::size_t i = 0; i < f.ids.size(); ++i) {
    put("{}", f.ids[i]);
    for (std::size_t c = 0; c < nc; ++c) put(" {}", f.values[i * nc + c]);
    put("\n");
  }
  out.append(b.data(), b.size());
}

}  // namespace delam::io
