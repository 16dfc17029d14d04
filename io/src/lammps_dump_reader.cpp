// Fast strict reader of LAMMPS text dumps (see lammps_dump.hpp).
#include <fmt/format.h>
#include <sys/mman.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <numeric>
#include <thread>
#include <unordered_set>

#include "delam/common/error.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/io/mapped_file.hpp"
#include "delam/io/text_scan.hpp"

namespace delam::io {

int column_index(const DumpFrame& frame, std::string_view name) {
  for (std::size_t c = 0; c < frame.columns.size(); ++c)
    if (frame.columns[c] == name) return static_cast<int>(c);
  return -1;
}

const char* to_string(CoordinateStyle style) {
  switch (style) {
    case CoordinateStyle::unwrapped:
      return "xu yu zu";
    case CoordinateStyle::wrapped_images:
      return "x y z + ix iy iz";
    case CoordinateStyle::wrapped:
      return "x y z";
    case CoordinateStyle::scaled_unwrapped:
      return "xsu ysu zsu";
    case CoordinateStyle::scaled_images:
      return "xs ys zs + ix iy iz";
    case CoordinateStyle::scaled:
      return "xs ys zs";
  }
  return "?";
}

namespace {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// Size a large vector, asking the kernel for transparent huge pages first: page faults on
/// fresh memory otherwise cost more than parsing the numbers (measured: ~40% of a 1 M-atom read).
template <class T>
void resize_large(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = begin + n * sizeof(T);
  const std::uintptr_t a = (begin + huge - 1) & ~(huge - 1), b = end & ~(huge - 1);
  if (b > a) ::madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);
  v.resize(n);
}

/// Line-by-line cursor over the mapped text that knows its line number and byte offset.
struct Cursor {
  std::string_view text;
  std::size_t pos = 0;
  int line = 0;  // number of the line last returned

  bool eof() const { return pos >= text.size(); }
  bool next(std::string_view& out) {
    if (pos >= text.size()) return false;
    const char* begin = text.data() + pos;
    const void* nl = std::memchr(begin, '\n', text.size() - pos);
    const std::size_t end =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - text.data()) : text.size();
    out = text.substr(pos, end - pos);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    pos = end + 1;
    ++line;
    return true;
  }
  /// Skip n lines; returns how many were skipped (fewer at end of file).
  std::int64_t skip(std::int64_t n) {
    std::int64_t done = 0;
    const char* base = text.data();
    while (done < n && pos < text.size()) {
      const void* nl = std::memchr(base + pos, '\n', text.size() - pos);
      pos = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) + 1 : text.size();
      ++done;
      ++line;
    }
    return done;
  }
};

/// Parse a decimal number at p (token ends at a blank, newline or `end`); returns the end of the
/// number or nullptr. Numbers with at most 15-16 significant digits and |exponent| <= 22 (every
/// LAMMPS "%g" value) take Clinger's exact fast path: one correctly rounded multiplication or
/// division of exactly representable doubles. Anything else goes to std::from_chars.
inline const char* parse_number(const char* p, const char* end, double& out) {
  static constexpr double pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* const start = p;
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  std::uint64_t mantissa = 0;
  int digits = 0, exponent = 0;
  const char* d0 = p;
  while (p < end && static_cast<unsigned>(*p - '0') < 10) {
    if (digits < 19)
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    else
      ++exponent;
    if (mantissa) ++digits;
    ++p;
  }
  bool any = p > d0;
  if (p < end && *p == '.') {
    ++p;
    const char* f0 = p;
    while (p < end && static_cast<unsigned>(*p - '0') < 10) {
      if (digits < 19) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        --exponent;
        if (mantissa) ++digits;
      }
      ++p;
    }
    any = any || p > f0;
  }
  if (any && p < end && (*p == 'e' || *p == 'E')) {
    const char* e = p + 1;
    bool eneg = false;
    if (e < end && (*e == '-' || *e == '+')) {
      eneg = *e == '-';
      ++e;
    }
    const char* e0 = e;
    int ev = 0;
    while (e < end && static_cast<unsigned>(*e - '0') < 10) {
      if (ev < 100000) ev = ev * 10 + (*e - '0');
      ++e;
    }
    if (e == e0) any = false;
    exponent += eneg ? -ev : ev;
    p = e;
  }
  const bool delimited = p == end || is_blank(*p) || *p == '\n';
  if (any && delimited && digits <= 19 && mantissa <= (std::uint64_t{1} << 53) && exponent >= -22 &&
      exponent <= 22) {
    double v = static_cast<double>(mantissa);
    v = exponent < 0 ? v / pow10[-exponent] : v * pow10[exponent];
    out = negative ? -v : v;
    return p;
  }
  // Slow path: long mantissas, large exponents, nan/inf, or garbage (rejected by the caller).
  const char* tok_end = start;
  while (tok_end < end && !is_blank(*tok_end) && *tok_end != '\n') ++tok_end;
  const char* s0 = (*start == '+') ? start + 1 : start;
  auto [ptr, ec] = std::from_chars(s0, tok_end, out);
  if (ec != std::errc() || ptr != tok_end) return nullptr;
  return ptr;
}

struct Header {
  DumpFrameInfo info;
  DumpBox box;
  std::vector<std::string> names;  ///< every column, including id
  int id_column = -1;
  std::size_t atoms_offset = 0;
  std::size_t atoms_end = 0;  ///< offset just past the last atom row
  int atoms_line = 0;         ///< line number of the first atom row
};

[[noreturn]] void fail(const std::string& file, int line, std::string_view reason) {
  throw InputError(file, line, reason);
}

bool number(std::string_view s, double& v) { return parse_double(trim(s), v); }

/// Parse a frame header at the cursor (which is at the frame's first item). Returns false at a
/// clean end of file.
bool parse_header(const std::string& file, Cursor& cur, Header& h) {
  std::string_view line;
  const std::size_t start = cur.pos;
  const int start_line = cur.line;
  if (!cur.next(line)) return false;
  if (trim(line).empty()) {
    // Blank lines are allowed only at the very end of the file.
    const std::string_view rest = cur.text.substr(start);
    if (rest.find_first_not_of(" \t\r\n") == std::string_view::npos) return false;
    fail(file, cur.line, "blank line inside the dump (expected \"ITEM: TIMESTEP\")");
  }
  h = Header{};
  h.info.offset = start;
  h.info.line = start_line + 1;
  auto need = [&](std::string_view what) {
    if (!cur.next(line))
      fail(file, cur.line, fmt::format("file ends before {} (truncated frame)", what));
    return trim(line);
  };
  std::string_view item = trim(line);
  // Optional items LAMMPS writes before the timestep (dump_modify units yes / time yes).
  while (item == "ITEM: UNITS" || item == "ITEM: TIME") {
    std::string_view value = need(item == "ITEM: UNITS" ? "the units name" : "the time value");
    double t;
    if (item == "ITEM: TIME" && !number(value, t))
      fail(file, cur.line, fmt::format("bad time value \"{}\"", value));
    item = need("ITEM: TIMESTEP");
  }
  if (item != "ITEM: TIMESTEP")
    fail(file, cur.line,
         fmt::format("expected \"ITEM: TIMESTEP\", found \"{}\"", item.substr(0, 60)));
  std::string_view v = need("the timestep");
  if (!parse_int(v, h.info.timestep)) fail(file, cur.line, fmt::format("bad timestep \"{}\"", v));
  if (need("ITEM: NUMBER OF ATOMS") != "ITEM: NUMBER OF ATOMS")
    fail(file, cur.line,
         fmt::format("expected \"ITEM: NUMBER OF ATOMS\", found \"{}\"", trim(line).substr(0, 60)));
  v = need("the atom count");
  if (!parse_int(v, h.info.atoms) || h.info.atoms < 0)
    fail(file, cur.line, fmt::format("bad atom count \"{}\"", v));
  if (h.info.atoms == 0) fail(file, cur.line, "frame has zero atoms");

  std::vector<std::string_view> f;
  need("ITEM: BOX BOUNDS");
  split_fields(line, f);
  if (f.size() < 3 || f[0] != "ITEM:" || f[1] != "BOX" || f[2] != "BOUNDS")
    fail(file, cur.line,
         fmt::format("expected \"ITEM: BOX BOUNDS\", found \"{}\"", trim(line).substr(0, 60)));
  std::size_t flag0 = 3;
  h.box.triclinic = f.size() > 3 && f[3] == "xy";
  if (h.box.triclinic) {
    if (f.size() < 6 || f[4] != "xz" || f[5] != "yz")
      fail(file, cur.line, "triclinic box header must read \"xy xz yz\"");
    flag0 = 6;
  }
  for (std::size_t d = 0; d < 3; ++d)
    if (flag0 + d < f.size()) h.box.flags[d] = std::string(f[flag0 + d]);
  double lo[3], hi[3], tilt[3] = {0, 0, 0};
  int bounds_line[3] = {0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    need("the box bounds");
    bounds_line[d] = cur.line;
    split_fields(line, f);
    const std::size_t want = h.box.triclinic ? 3 : 2;
    if (f.size() != want || !parse_double(f[0], lo[d]) || !parse_double(f[1], hi[d]) ||
        (h.box.triclinic && !parse_double(f[2], tilt[d])) || !std::isfinite(lo[d]) ||
        !std::isfinite(hi[d]) || !std::isfinite(tilt[d]))
      fail(file, cur.line,
           fmt::format("bad box bounds \"{}\" (expected {} finite numbers)", trim(line), want));
  }
  if (h.box.triclinic) {
    // LAMMPS prints the bounding box; recover the parallelepiped (Howto_triclinic).
    const double xy = tilt[0], xz = tilt[1], yz = tilt[2];
    h.box.xy = xy;
    h.box.xz = xz;
    h.box.yz = yz;
    lo[0] -= std::min({0.0, xy, xz, xy + xz});
    hi[0] -= std::max({0.0, xy, xz, xy + xz});
    lo[1] -= std::min(0.0, yz);
    hi[1] -= std::max(0.0, yz);
  }
  for (int d = 0; d < 3; ++d) {
    if (!(hi[d] >= lo[d]))
      fail(file, bounds_line[d], fmt::format("box dimension {} has hi < lo", "xyz"[d]));
    // A periodic dimension of zero length has no images to wrap into (every minimum-image
    // distance divides by it): the heights measured from it would be NaN.
    if (!h.box.flags[d].empty() && h.box.flags[d][0] == 'p' && !(hi[d] > lo[d]))
      fail(file, bounds_line[d],
           fmt::format("box dimension {} is periodic ({}) and has zero length (hi = lo = {})",
                       "xyz"[d], h.box.flags[d], lo[d]));
  }
  h.box.lo = {lo[0], lo[1], lo[2]};
  h.box.hi = {hi[0], hi[1], hi[2]};

  need("ITEM: ATOMS");
  split_fields(line, f);
  if (f.size() < 3 || f[0] != "ITEM:" || f[1] != "ATOMS")
    fail(file, cur.line,
         fmt::format("expected \"ITEM: ATOMS <columns>\", found \"{}\"", trim(line).substr(0, 60)));
  std::unordered_set<std::string_view> seen;
  for (std::size_t k = 2; k < f.size(); ++k) {
    if (!seen.insert(f[k]).second)
      fail(file, cur.line, fmt::format("column \"{}\" appears twice", f[k]));
    if (f[k] == "id") h.id_column = static_cast<int>(k - 2);
    h.names.emplace_back(f[k]);
  }
  if (h.id_column < 0) fail(file, cur.line, "dump has no id column (delam needs atom ids)");
  h.atoms_offset = cur.pos;
  h.atoms_line = cur.line + 1;
  return true;
}

/// Skip the atom rows of a frame, failing if the file ends inside them. This is what bounds every
/// allocation by the file: a frame's arrays are sized only after its declared rows were found.
void skip_atoms(const std::string& file, Cursor& cur, Header& h) {
  const std::int64_t got = cur.skip(h.info.atoms);
  if (got < h.info.atoms)
    fail(file, cur.line,
         fmt::format("file ends after {} of {} atom lines of timestep {} (truncated frame)", got,
                     h.info.atoms, h.info.timestep));
  h.atoms_end = cur.pos;
}

struct RowError {
  std::int64_t row = -1;
  std::string message;
};

/// Column plan: what to do with each column of a row.
struct Plan {
  std::size_t ncols = 0;
  int id_column = -1;
  std::vector<int> target;  ///< output column index, or -1 to skip
  std::size_t nkept = 0;
  const std::vector<std::string>* names = nullptr;
};

/// Parse rows [row0, row0 + nrows) starting at text offset `begin`. Returns false on the first
/// error (recorded in err).
bool parse_rows(std::string_view text, std::size_t begin, std::int64_t row0, std::int64_t nrows,
                const Plan& plan, std::int64_t* ids, double* values, RowError& err) {
  const char* p = text.data() + begin;
  const char* const end = text.data() + text.size();
  auto token = [](const char* a, const char* e) {
    const char* b = a;
    while (b < e && !is_blank(*b) && *b != '\n') ++b;
    return std::string_view(a, static_cast<std::size_t>(b - a));
  };
  for (std::int64_t r = row0; r < row0 + nrows; ++r) {
    double* out = values + static_cast<std::size_t>(r) * plan.nkept;
    std::size_t c = 0;
    // Tokens end at a blank or the newline; the number parsers stop at the delimiter.
    while (true) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end || *p == '\n') break;
      if (c >= plan.ncols) {
        err = {r, fmt::format("expected {} columns, found more", plan.ncols)};
        return false;
      }
      const char* tok = p;
      if (static_cast<int>(c) == plan.id_column) {
        std::int64_t id;
        const char* t = (*tok == '+') ? tok + 1 : tok;
        auto [ptr, ec] = std::from_chars(t, end, id);
        if (ec != std::errc() || id < 1 || (ptr != end && !is_blank(*ptr) && *ptr != '\n')) {
          err = {r, fmt::format("bad atom id \"{}\"", token(tok, end))};
          return false;
        }
        ids[r] = id;
        p = ptr;
      } else if (const int t = plan.target[c]; t >= 0) {
        double v;
        const char* q = parse_number(tok, end, v);
        if (!q) {
          err = {r,
                 fmt::format("bad number \"{}\" in column {}", token(tok, end), (*plan.names)[c])};
          return false;
        }
        if (!std::isfinite(v)) {
          err = {r, fmt::format("non-finite value \"{}\" in column {}", token(tok, end),
                                (*plan.names)[c])};
          return false;
        }
        out[t] = v;
        p = q;
      } else {
        while (p < end && !is_blank(*p) && *p != '\n') ++p;
      }
      ++c;
    }
    if (c != plan.ncols) {
      err = {r, fmt::format("expected {} columns, found {}", plan.ncols, c)};
      return false;
    }
    if (p < end) ++p;  // the newline
  }
  return true;
}

DumpFrame parse_frame(const std::string& file, std::string_view text, const Header& h,
                      const std::vector<std::string>& wanted, int threads) {
  DumpFrame fr;
  fr.timestep = h.info.timestep;
  fr.box = h.box;
  fr.file = file;
  fr.first_atom_line = h.atoms_line;
  Plan plan;
  plan.ncols = h.names.size();
  plan.id_column = h.id_column;
  plan.names = &h.names;
  plan.target.assign(plan.ncols, -1);
  if (wanted.empty()) {
    for (std::size_t c = 0; c < plan.ncols; ++c)
      if (static_cast<int>(c) != h.id_column) {
        plan.target[c] = static_cast<int>(fr.columns.size());
        fr.columns.push_back(h.names[c]);
      }
  } else {
    for (const std::string& w : wanted) {
      if (w == "id") continue;
      auto it = std::find(h.names.begin(), h.names.end(), w);
      if (it == h.names.end())
        fail(file, h.atoms_line - 1, fmt::format("dump has no column \"{}\"", w));
      const auto c = static_cast<std::size_t>(it - h.names.begin());
      if (plan.target[c] >= 0) continue;
      plan.target[c] = static_cast<int>(fr.columns.size());
      fr.columns.push_back(w);
    }
  }
  plan.nkept = fr.columns.size();
  const auto n = static_cast<std::size_t>(h.info.atoms);
  resize_large(fr.ids, n);
  resize_large(fr.values, n * plan.nkept);

  // Split the atom block into chunks at line starts; each chunk's first row is found by
  // counting newlines (cheap next to number conversion).
  const int nt = std::max(1, std::min<int>(threads, static_cast<int>(n / 20000) + 1));
  std::vector<std::size_t> chunk_begin(static_cast<std::size_t>(nt) + 1);
  std::vector<std::int64_t> chunk_row(static_cast<std::size_t>(nt) + 1);
  {
    const std::size_t block_end = h.atoms_end;
    const std::size_t span = block_end - h.atoms_offset;
    chunk_begin[0] = h.atoms_offset;
    chunk_row[0] = 0;
    for (int t = 1; t < nt; ++t) {
      std::size_t pos =
          h.atoms_offset + span * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
      const void* nl = std::memchr(text.data() + pos, '\n', block_end - pos);
      pos =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - text.data()) + 1 : block_end;
      chunk_begin[static_cast<std::size_t>(t)] =
          std::max(pos, chunk_begin[static_cast<std::size_t>(t) - 1]);
    }
    chunk_begin[static_cast<std::size_t>(nt)] = block_end;
    for (int t = 1; t < nt; ++t) {
      const std::size_t a = chunk_begin[static_cast<std::size_t>(t) - 1],
                        b = chunk_begin[static_cast<std::size_t>(t)];
      chunk_row[static_cast<std::size_t>(t)] = chunk_row[static_cast<std::size_t>(t) - 1] +
                                               std::count(text.data() + a, text.data() + b, '\n');
    }
    chunk_row[static_cast<std::size_t>(nt)] = h.info.atoms;
  }
  std::vector<RowError> errors(static_cast<std::size_t>(nt));
  auto work = [&](int t) {
    const auto ti = static_cast<std::size_t>(t);
    parse_rows(text, chunk_begin[ti], chunk_row[ti], chunk_row[ti + 1] - chunk_row[ti], plan,
               fr.ids.data(), fr.values.data(), errors[ti]);
  };
  if (nt == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < nt; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  for (const RowError& e : errors)
    if (e.row >= 0) fail(file, h.atoms_line + static_cast<int>(e.row), e.message);
  return fr;
}

/// The one scan of a dump's frame headers: calls on_frame(header) for every frame in file
/// order, each after its header was parsed and its atom rows were found (skip_atoms), so that a
/// caller may parse the frame at once. Throws at the first malformed header or short frame, and
/// when the file has no frame.
template <class OnFrame>
void for_each_frame_header(const std::string& file, std::string_view text, OnFrame&& on_frame) {
  Cursor cur{text, 0, 0};
  Header h;
  bool any = false;
  while (parse_header(file, cur, h)) {
    skip_atoms(file, cur, h);
    any = true;
    on_frame(h);
  }
  if (!any) throw InputError(file, 0, "no frames in dump file (empty file?)");
}

}  // namespace

std::vector<DumpFrameInfo> scan_dump(const std::string& file) {
  MappedFile map(file, "LAMMPS dump file");
  std::vector<DumpFrameInfo> frames;
  for_each_frame_header(file, map.text(), [&](const Header& h) { frames.push_back(h.info); });
  return frames;
}

DumpFrame read_dump_frame(const std::string& file, const DumpReadOptions& options) {
  MappedFile map(file, "LAMMPS dump file");
  std::vector<Header> headers;
  for_each_frame_header(file, map.text(), [&](const Header& h) { headers.push_back(h); });
  const auto nf = static_cast<std::int64_t>(headers.size());
  const std::int64_t index = options.frame < 0 ? nf + options.frame : options.frame;
  if (index < 0 || index >= nf)
    throw InputError(file, 0, "frame", std::to_string(options.frame),
                     fmt::format("the dump has {} frame(s) (0..{}, or -1 = last)", nf, nf - 1));
  return parse_frame(file, map.text(), headers[static_cast<std::size_t>(index)], options.columns,
                     options.threads);
}

std::vector<DumpFrame> read_dump(const std::string& file) {
  MappedFile map(file, "LAMMPS dump file");
  std::vector<DumpFrame> frames;
  for_each_frame_header(file, map.text(), [&](const Header& h) {
    frames.push_back(parse_frame(file, map.text(), h, {}, 1));
  });
  return frames;
}

DumpPositions dump_positions(const DumpFrame& fr) {
  auto col = [&](std::string_view name) { return column_index(fr, name); };
  struct Choice {
    CoordinateStyle style;
    const char* names[3];
    bool images;
  };
  static const Choice choices[] = {
      {CoordinateStyle::unwrapped, {"xu", "yu", "zu"}, false},
      {CoordinateStyle::wrapped_images, {"x", "y", "z"}, true},
      {CoordinateStyle::wrapped, {"x", "y", "z"}, false},
      {CoordinateStyle::scaled_unwrapped, {"xsu", "ysu", "zsu"}, false},
      {CoordinateStyle::scaled_images, {"xs", "ys", "zs"}, true},
      {CoordinateStyle::scaled, {"xs", "ys", "zs"}, false},
  };
  const int ix = col("ix"), iy = col("iy"), iz = col("iz");
  const bool have_images = ix >= 0 && iy >= 0 && iz >= 0;
  const Choice* chosen = nullptr;
  int c[3] = {-1, -1, -1};
  for (const Choice& ch : choices) {
    if (ch.images && !have_images) continue;
    int k[3] = {col(ch.names[0]), col(ch.names[1]), col(ch.names[2])};
    if (k[0] >= 0 && k[1] >= 0 && k[2] >= 0) {
      chosen = &ch;
      std::copy(k, k + 3, c);
      break;
    }
  }
  if (!chosen)
    throw InputError(
        fr.file, fr.first_atom_line - 1,
        "dump has no complete coordinate columns (need x y z, xs ys zs, xu yu zu or xsu ysu zsu)");
  const std::size_t n = fr.ids.size(), nc = fr.columns.size();
  DumpPositions out;
  out.style = chosen->style;
  resize_large(out.rows, n);
  std::iota(out.rows.begin(), out.rows.end(), std::size_t{0});
  if (!std::is_sorted(fr.ids.begin(), fr.ids.end()))
    std::sort(out.rows.begin(), out.rows.end(),
              [&](std::size_t a, std::size_t b) { return fr.ids[a] < fr.ids[b]; });
  resize_large(out.ids, n);
  resize_large(out.x, n);
  const bool scaled = chosen->style == CoordinateStyle::scaled ||
                      chosen->style == CoordinateStyle::scaled_images ||
                      chosen->style == CoordinateStyle::scaled_unwrapped;
  const Vec3 A = fr.box.a(), B = fr.box.b(), C = fr.box.c();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = out.rows[k];
    out.ids[k] = fr.ids[r];
    if (k > 0 && out.ids[k] == out.ids[k - 1]) {
      // The sort is not stable: cite the later row in the file, and the earlier one.
      const std::size_t first = std::min(r, out.rows[k - 1]), again = std::max(r, out.rows[k - 1]);
      throw InputError(fr.file, fr.first_atom_line + static_cast<int>(again),
                       fmt::format("duplicate atom id {} (first at line {})", out.ids[k],
                                   fr.first_atom_line + static_cast<int>(first)));
    }
    const double* v = &fr.values[r * nc];
    Vec3 p{v[c[0]], v[c[1]], v[c[2]]};
    if (scaled) p = fr.box.lo + p.x * A + p.y * B + p.z * C;
    if (chosen->images) p += v[ix] * A + v[iy] * B + v[iz] * C;
    out.x[k] = p;
  }
  return out;
}

std::vector<double> dump_column_sorted(const DumpFrame& fr, const DumpPositions& pos,
                                       std::string_view name) {
  const int c = column_index(fr, name);
  if (c < 0) return {};
  const std::size_t nc = fr.columns.size();
  std::vector<double> out(pos.rows.size());
  for (std::size_t k = 0; k < pos.rows.size(); ++k)
    out[k] = fr.values[pos.rows[k] * nc + static_cast<std::size_t>(c)];
  return out;
}

}  // namespace delam::io
