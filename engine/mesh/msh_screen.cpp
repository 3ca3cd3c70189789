// SPDX-License-Identifier: GPL-3.0-or-later
// The .msh screen: a walk over a .msh file's sections that refuses what Gmsh 4.8 mishandles.
#include "engine/mesh/msh_screen.hpp"

#include <gmsh.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh/msh_tags.hpp"

namespace gouge::detail {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string shown(std::string_view tok) {
  std::string s;
  for (const char c : tok.substr(0, 24)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      s += c;
    } else {  // control and non-ASCII bytes as \xNN, so the message stays one readable line
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      s += buf;
    }
  }
  if (tok.size() > 24) s += "...";
  return s;
}

// The walk behind screen_msh (msh_screen.hpp says what it refuses and why).
class MshScreen {
 public:
  MshScreen(const std::string& bytes, std::string origin)
      : s_(bytes), origin_(std::move(origin)), limit_(bytes.size()) {}

  ScreenedMsh run() {
    header();
    std::vector<std::pair<std::size_t, std::size_t>> kept{{0, pos_}};  // byte ranges passed on
    std::vector<std::string> dropped;
    for (;;) {
      skip_space();
      if (pos_ >= s_.size()) break;
      if (s_[pos_] != '$') {  // Gmsh skips text between sections too
        line();
        continue;
      }
      const std::size_t start = pos_;
      ++pos_;
      const std::string name(trim(line()));
      bool keep = true;
      if (name.empty() || name.rfind("End", 0) == 0) fail("unexpected '$" + name + "'");
      if (name == "MeshFormat") {
        fail("second $MeshFormat section");
      } else if (name == "Nodes") {
        if (version_ >= 4) nodes4();
        else nodes2(false);
        expect_end(name);
      } else if (name == "ParametricNodes" && version_ < 4) {
        nodes2(true);
        expect_end(name);
      } else if (name == "Elements") {
        if (version_ >= 4) elements4();
        else elements2();
        expect_end(name);
      } else if (name == "Entities" && version_ >= 4) {
        entities();
        expect_end(name);
      } else if (name == "PhysicalNames") {
        physical_names();
        expect_end(name);
      } else {
        keep = false;
        skip_section(name);
        dropped.push_back(name);
      }
      if (keep) kept.emplace_back(start, pos_);
    }
    if (!dropped.empty()) {
      std::string list;
      for (const auto& d : dropped) list += " $" + d;
      spdlog::debug("{}: sections not used by gouge, not passed to Gmsh:{}", origin_, list);
    }
    ScreenedMsh out;
    out.tags = patches_.resolve(origin_);
    out.text.reserve(s_.size());
    for (const auto& [a, b] : kept) {
      patches_.apply(s_, a, b, swap_, out.text);
      if (out.text.back() != '\n') out.text += '\n';
    }
    return out;
  }

 private:
  using Use = TagPatches::Use;
  static constexpr std::uint64_t kMaxTag = INT_MAX;        // MSH 2 binary tags are int32
  static constexpr std::uint64_t kAnyTag = UINT64_MAX;     // ASCII and MSH 4 binary: size_t

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(origin_ + ": " + what + " (at byte " + std::to_string(pos_) + ")");
  }

  std::uint64_t left() const { return s_.size() - pos_; }

  static bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

  void skip_space() {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
  }

  // The rest of the current line (without the newline); moves to the start of the next.
  std::string_view line() {
    const std::size_t end = s_.find('\n', pos_);
    const std::size_t stop = end == std::string::npos ? s_.size() : end;
    std::string_view l(s_.data() + pos_, stop - pos_);
    pos_ = end == std::string::npos ? s_.size() : end + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  }

  std::string_view token(const char* what) {
    skip_space();
    if (pos_ >= s_.size()) fail(std::string("file ends before ") + what + " (truncated?)");
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    return std::string_view(s_.data() + start, pos_ - start);
  }

  // Parses all of t as an unsigned decimal; false if it is not one or does not fit.
  static bool parse_unsigned(std::string_view t, std::uint64_t& v) {
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size();
  }

  std::uint64_t bounded(std::uint64_t v, const char* what) const {
    if (v > limit_)
      fail(std::string(what) + " is " + std::to_string(v) + ", more than a file of " +
           std::to_string(limit_) + " bytes can hold");
    return v;
  }

  // An unsigned decimal count, at most the file size.
  std::uint64_t count(const char* what) {
    const std::string_view t = token(what);
    std::uint64_t v = 0;
    if (!parse_unsigned(t, v))
      fail(std::string("expected ") + what + " (a count), found '" + shown(t) + "'");
    return bounded(v, what);
  }

  std::int64_t integer(const char* what) {
    const std::string_view t = token(what);
    std::int64_t v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size() || v < INT_MIN || v > INT_MAX)
      fail(std::string("expected ") + what + " (an integer), found '" + shown(t) + "'");
    return v;
  }

  void check_tag(std::uint64_t v, std::uint64_t min, std::uint64_t max, const char* what) const {
    if (v < min || v > max)
      fail(std::string(what) + " " + std::to_string(v) + " is outside " + std::to_string(min) +
           ".." + std::to_string(max));
  }

  // An ASCII tag token t (a view into s_), at least min, recorded for renumbering as `use`.
  void tag(std::string_view t, std::uint64_t min, const char* what, Use use) {
    std::uint64_t v = 0;
    if (!parse_unsigned(t, v))
      fail(std::string("expected ") + what + ", found '" + shown(t) + "'");
    check_tag(v, min, kAnyTag, what);
    patches_.add(static_cast<std::size_t>(t.data() - s_.data()), t.size(), 0, use, v);
  }

  void tag(std::uint64_t min, const char* what, Use use) { tag(token(what), min, what, use); }

  // A binary tag of T (uint64 in MSH 4, int32 in MSH 2), in min..max, recorded as `use`.
  template <class T>
  void raw_tag(std::uint64_t min, std::uint64_t max, const char* what, Use use) {
    const std::size_t at = pos_;
    const T t = raw<T>(what);
    if constexpr (std::is_signed_v<T>)
      if (t < 0) fail(std::string(what) + " " + std::to_string(t) + " is negative");
    const auto v = static_cast<std::uint64_t>(t);
    check_tag(v, min, max, what);
    patches_.add(at, sizeof(T), sizeof(T), use, v);
  }

  void reals(std::uint64_t n, const char* what) {
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string_view t = token(what);
      if (t.size() > 1 && t.front() == '+') t.remove_prefix(1);
      double v = 0;
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if ((ec != std::errc() && ec != std::errc::result_out_of_range) ||
          p != t.data() + t.size())
        fail(std::string("expected ") + what + " (a number), found '" + shown(t) + "'");
    }
  }

  void integers(std::uint64_t n, const char* what) {
    for (std::uint64_t i = 0; i < n; ++i) integer(what);
  }

  template <class T>
  T raw(const char* what) {
    if (left() < sizeof(T)) fail(std::string("file ends inside ") + what + " (truncated?)");
    unsigned char b[sizeof(T)];
    std::memcpy(b, s_.data() + pos_, sizeof(T));
    if (swap_) std::reverse(std::begin(b), std::end(b));
    T v;
    std::memcpy(&v, b, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  std::int64_t raw_int(const char* what) { return raw<std::int32_t>(what); }

  // A binary size_t count of items taking at least item_bytes each in the bytes left.
  std::uint64_t raw_count(const char* what, std::uint64_t item_bytes) {
    const std::uint64_t n = raw<std::uint64_t>(what);
    if (n > left() / item_bytes)
      fail(std::string(what) + " is " + std::to_string(n) + ", more than the " +
           std::to_string(left()) + " bytes left in the file can hold");
    return bounded(n, what);
  }

  void skip_bytes(std::uint64_t n, const char* what) {
    if (n > left()) fail(std::string("file ends inside ") + what + " (truncated?)");
    pos_ += n;
  }

  void expect_end(const std::string& name) {
    skip_space();
    const std::string marker = "$End" + name;
    if (s_.compare(pos_, marker.size(), marker) != 0)
      fail("expected " + marker + " where the counts of $" + name + " end");
    line();
  }

  // Moves past the line "$End<name>" that closes a section not walked.
  void skip_section(const std::string& name) {
    const std::string marker = "$End" + name;
    std::size_t p = pos_;
    for (;;) {
      p = s_.find(marker, p);
      if (p == std::string::npos) fail("section $" + name + " has no " + marker + " (truncated?)");
      if (p == 0 || s_[p - 1] == '\n') break;
      ++p;
    }
    pos_ = p;
    line();
  }

  void header() {
    const std::string_view magic = "$MeshFormat";
    if (s_.compare(0, magic.size(), magic) != 0)
      throw InputError(origin_ +
                       ": not a Gmsh .msh file (it does not start with $MeshFormat; only MSH "
                       "2.x and 4.x are read)");
    pos_ = magic.size();
    if (!trim(line()).empty()) fail("unexpected text after $MeshFormat");
    const std::string_view fmt = line();
    std::istringstream in{std::string(fmt)};
    std::string version;
    int file_type = -1, data_size = -1;
    in >> version >> file_type >> data_size;
    const auto [p, ec] = std::from_chars(version.data(), version.data() + version.size(), version_);
    if (!in || ec != std::errc() || p != version.data() + version.size())
      fail("cannot read the format line '" + shown(fmt) + "'");
    if (!((version_ >= 2 && version_ < 3) || (version_ >= 4 && version_ < 5)))
      fail("MSH format version " + version + " is not supported (2.x or 4.x)");
    if (file_type != 0 && file_type != 1) fail("file type must be 0 (ASCII) or 1 (binary)");
    if (data_size != 8) fail("data size must be 8");
    binary_ = file_type == 1;
    if (binary_ && version_ < 4.1 && version_ >= 4)
      fail("binary MSH 4.0 is not supported (save as MSH 4.1 or 2.2)");
    if (binary_) {
      const std::int32_t one = raw<std::int32_t>("$MeshFormat");
      if (one != 1) {
        unsigned char b[4];
        std::memcpy(b, &one, 4);
        std::reverse(b, b + 4);
        std::int32_t swapped = 0;
        std::memcpy(&swapped, b, 4);
        if (swapped != 1) fail("bad byte-order mark in binary $MeshFormat");
        swap_ = true;
      }
    }
    expect_end("MeshFormat");
  }

  int nodes_per_element(std::int64_t type) {
    const auto it = nodes_per_type_.find(type);
    if (it != nodes_per_type_.end()) return it->second;
    int n = 0;
    if (type > 0 && type < INT_MAX) {
      try {
        std::string name;
        int dim = 0, order = 0, primary = 0;
        std::vector<double> local;
        gmsh::model::mesh::getElementProperties(static_cast<int>(type), name, dim, order, n,
                                                local, primary);
      } catch (...) {
        n = 0;
      }
    }
    if (n <= 0) fail("unknown element type " + std::to_string(type));
    nodes_per_type_.emplace(type, n);
    return n;
  }

  // Gmsh reads the count from its own line, then per name the dimension (MSH > 2.0) and tag
  // with fscanf and the quoted name from the rest of that line with fgets.
  void physical_names() {
    const std::string_view first = trim(line());
    std::uint64_t n = 0;
    if (!parse_unsigned(first, n))
      fail("expected the number of physical names alone on its line, found '" + shown(first) +
           "'");
    bounded(n, "number of physical names");
    for (std::uint64_t i = 0; i < n; ++i) {
      if (version_ > 2.0) {
        const std::int64_t dim = integer("physical group dimension");
        if (dim < 0 || dim > 3) fail("physical group dimension " + std::to_string(dim));
      }
      const std::int64_t tag = integer("physical group tag");
      if (tag < 1) fail("physical group tag " + std::to_string(tag) + " is not positive");
      const std::string_view rest = line();
      const std::size_t open = rest.find('"');
      if (rest.size() > 200 || open == std::string_view::npos ||
          rest.find('"', open + 1) == std::string_view::npos)
        fail("expected a physical name in double quotes (at most 200 characters)");
    }
  }

  void entities() {
    std::uint64_t num[4];
    for (auto& n : num)
      n = binary_ ? raw_count("number of entities", 28) : count("number of entities");
    for (int dim = 0; dim < 4; ++dim) {
      for (std::uint64_t i = 0; i < num[dim]; ++i) {
        if (binary_) {
          skip_bytes(4 + 8 * (dim > 0 ? 6 : 3), "$Entities");
          skip_bytes(4 * raw_count("number of physical tags", 4), "$Entities");
          if (dim > 0) skip_bytes(4 * raw_count("number of bounding entities", 4), "$Entities");
        } else {
          integer("entity tag");
          reals((version_ >= 4.1 && dim == 0) ? 3 : 6, "entity bounding box");
          integers(count("number of physical tags"), "physical tag");
          if (dim > 0) integers(count("number of bounding entities"), "bounding entity tag");
        }
      }
    }
  }

  // Block header of $Nodes or $Elements in MSH 4: entity dimension, entity tag, third field
  // (parametric flag or element type) and the number of items in the block.
  struct Block4 {
    std::int64_t dim, third;
    std::uint64_t n;
  };

  Block4 block4(const char* what, std::uint64_t min_item_bytes) {
    Block4 b{};
    if (binary_) {
      b.dim = raw_int("block header");
      raw_int("block header");
      b.third = raw_int("block header");
      b.n = raw_count(what, min_item_bytes);
    } else if (version_ >= 4.1) {
      b.dim = integer("entity dimension");
      integer("entity tag");
      b.third = integer("block header");
      b.n = count(what);
    } else {
      integer("entity tag");
      b.dim = integer("entity dimension");
      b.third = integer("block header");
      b.n = count(what);
    }
    if (b.dim < 0 || b.dim > 3) fail("entity dimension " + std::to_string(b.dim) + " in a block");
    return b;
  }

  // Section header of $Nodes or $Elements in MSH 4: number of blocks and total items.
  std::pair<std::uint64_t, std::uint64_t> section4(const char* what, std::uint64_t item_bytes,
                                                   Use min_use, Use max_use) {
    std::uint64_t blocks = 0, total = 0;
    if (binary_) {
      blocks = raw_count("number of blocks", 20);
      total = raw_count(what, item_bytes);
      raw_tag<std::uint64_t>(0, kAnyTag, "minimum tag", min_use);
      raw_tag<std::uint64_t>(0, kAnyTag, "maximum tag", max_use);
    } else {
      blocks = count("number of blocks");
      total = count(what);
      if (version_ >= 4.1) {  // any size_t: the tags may be sparse
        tag(0, "minimum tag", min_use);
        tag(0, "maximum tag", max_use);
      }
    }
    return {blocks, total};
  }

  void nodes4() {
    const auto [blocks, total] =
        section4("number of nodes", 32, Use::NodeMin, Use::NodeMax);
    std::uint64_t seen = 0;
    for (std::uint64_t i = 0; i < blocks; ++i) {
      const Block4 b = block4("number of nodes in a block", 32);
      if (b.third != 0 && b.third != 1) fail("parametric flag must be 0 or 1");
      if (b.n > total - seen)
        fail("node blocks hold more nodes than the $Nodes header's " + std::to_string(total));
      seen += b.n;
      const std::uint64_t per = 3 + (b.third != 0 ? static_cast<std::uint64_t>(b.dim) : 0);
      if (binary_) {
        if (b.n > left() / (8 * (1 + per))) fail("file ends inside a node block (truncated?)");
        for (std::uint64_t k = 0; k < b.n; ++k)
          raw_tag<std::uint64_t>(1, kAnyTag, "node tag", Use::Node);
        pos_ += b.n * 8 * per;
      } else if (version_ >= 4.1) {
        for (std::uint64_t k = 0; k < b.n; ++k) tag(1, "node tag", Use::Node);
        reals(b.n * per, "node coordinate");
      } else {
        for (std::uint64_t k = 0; k < b.n; ++k) {
          tag(1, "node tag", Use::Node);
          reals(per, "node coordinate");
        }
      }
    }
    if (seen != total)
      fail("the $Nodes header declares " + std::to_string(total) + " nodes, its blocks hold " +
           std::to_string(seen));
  }

  // Gmsh reads an ASCII MSH 4 element as a tag and then its node tags from the rest of that
  // line, which must hold exactly as many as the element type has.
  void element_line4(int nodes) {
    tag(1, "element tag", Use::Element);
    const std::string_view rest = line();
    if (rest.size() > 9000) fail("element line too long");
    std::size_t p = 0;
    int found = 0;
    for (;;) {
      while (p < rest.size() && is_space(rest[p])) ++p;
      if (p >= rest.size()) break;
      const std::size_t start = p;
      while (p < rest.size() && !is_space(rest[p])) ++p;
      if (++found > nodes) break;
      tag(rest.substr(start, p - start), 1, "element node tag", Use::NodeRef);
    }
    if (found != nodes)
      fail("element line has " + std::string(found > nodes ? "more" : "fewer") + " than " +
           std::to_string(nodes) + " node tags");
  }

  void elements4() {
    const auto [blocks, total] =
        section4("number of elements", 16, Use::ElementMin, Use::ElementMax);
    std::uint64_t seen = 0;
    for (std::uint64_t i = 0; i < blocks; ++i) {
      const Block4 b = block4("number of elements in a block", 16);
      const int nodes = nodes_per_element(b.third);
      if (b.n > total - seen)
        fail("element blocks hold more elements than the $Elements header's " +
             std::to_string(total));
      seen += b.n;
      if (binary_) {
        const std::uint64_t per = 1 + static_cast<std::uint64_t>(nodes);
        if (b.n > left() / (8 * per)) fail("file ends inside an element block (truncated?)");
        for (std::uint64_t k = 0; k < b.n * per; ++k) {
          if (k % per == 0) raw_tag<std::uint64_t>(1, kAnyTag, "element tag", Use::Element);
          else raw_tag<std::uint64_t>(1, kAnyTag, "element node tag", Use::NodeRef);
        }
      } else {
        for (std::uint64_t k = 0; k < b.n; ++k) element_line4(nodes);
      }
    }
    if (seen != total)
      fail("the $Elements header declares " + std::to_string(total) + " elements, its blocks "
           "hold " + std::to_string(seen));
  }

  // MSH 2 $Nodes (tag x y z) or $ParametricNodes (tag x y z, entity dimension and tag, then as
  // many parametric coordinates as that dimension, 0 to 2).
  void nodes2(bool parametric) {
    const std::uint64_t n = count("number of nodes");
    if (n > INT_MAX) fail("too many nodes for MSH 2");
    if (binary_) {
      line();
      if (n > left() / 28) fail("file ends inside the nodes (truncated?)");
    }
    for (std::uint64_t i = 0; i < n; ++i) {
      std::int64_t dim = 0;
      if (binary_) {
        raw_tag<std::int32_t>(0, kMaxTag, "node tag", Use::Node);
        skip_bytes(24, "node coordinates");
        if (parametric) {
          dim = raw_int("node entity dimension");
          skip_bytes(4, "node entity tag");
        }
      } else {
        tag(0, "node tag", Use::Node);
        reals(3, "node coordinate");
        if (parametric) {
          dim = integer("node entity dimension");
          integer("node entity tag");
        }
      }
      if (dim < 0 || dim > 3) fail("node entity dimension " + std::to_string(dim));
      const std::uint64_t params = dim == 1 ? 1 : dim == 2 ? 2 : 0;
      if (binary_) skip_bytes(8 * params, "parametric coordinates");
      else reals(params, "parametric coordinate");
    }
  }

  void elements2() {
    const std::uint64_t total = count("number of elements");
    if (total > INT_MAX) fail("too many elements for MSH 2");
    if (binary_) {
      line();
      std::uint64_t seen = 0;
      while (seen < total) {
        const std::int64_t type = raw_int("element block header");
        const std::int64_t k = raw_int("element block header");
        const std::int64_t tags = raw_int("element block header");
        if (k <= 0 || static_cast<std::uint64_t>(k) > total - seen)
          fail("element block of " + std::to_string(k) + " elements does not fit the $Elements "
               "header's " + std::to_string(total));
        if (tags < 0) fail("negative number of element tags");
        const auto nodes = static_cast<std::uint64_t>(nodes_per_element(type));
        const std::uint64_t per = 1 + static_cast<std::uint64_t>(tags) + nodes;
        if (static_cast<std::uint64_t>(k) > left() / (4 * per))
          fail("file ends inside $Elements (truncated?)");
        for (std::int64_t e = 0; e < k; ++e) {
          raw_tag<std::int32_t>(0, kMaxTag, "element tag", Use::Element);
          skip_bytes(4 * static_cast<std::uint64_t>(tags), "element tags");
          for (std::uint64_t j = 0; j < nodes; ++j)
            raw_tag<std::int32_t>(0, kMaxTag, "element node tag", Use::NodeRef);
        }
        seen += static_cast<std::uint64_t>(k);
      }
    } else {
      for (std::uint64_t i = 0; i < total; ++i) {
        tag(0, "element tag", Use::Element);
        const int nodes = nodes_per_element(integer("element type"));
        integers(count("number of element tags"), "element tag");
        for (int j = 0; j < nodes; ++j) tag(0, "element node tag", Use::NodeRef);
      }
    }
  }

  const std::string& s_;
  std::string origin_;
  std::uint64_t limit_;
  std::size_t pos_ = 0;
  double version_ = 0;
  bool binary_ = false;
  bool swap_ = false;
  std::map<std::int64_t, int> nodes_per_type_;
  TagPatches patches_;
};

}  // namespace

ScreenedMsh screen_msh(const std::string& bytes, const std::string& origin) {
  return MshScreen(bytes, origin).run();
}

}  // namespace gouge::detail
