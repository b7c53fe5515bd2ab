#include "polygon_soup.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

namespace isopart {
namespace {

[[noreturn]] void fail(const std::string& problem) {
  throw SoupError(problem);
}

constexpr std::size_t max_count = std::numeric_limits<int>::max() / 2;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// A read position in the file's bytes with the few token rules the text formats share.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}

  bool at_end() const { return position_ >= bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - position_; }
  std::size_t position() const { return position_; }
  void seek(std::size_t position) { position_ = std::min(position, bytes_.size()); }

  // Skips blanks on this line (not the newline).
  void skip_blanks() {
    while (!at_end() && is_space(bytes_[position_])) ++position_;
  }
  // Skips blanks, newlines and, where `comment` is set, comments from it to the line end.
  void skip_whitespace(char comment = '\0') {
    for (;;) {
      skip_blanks();
      if (at_end()) return;
      const char c = bytes_[position_];
      if (c == '\n') {
        ++position_;
      } else if (comment != '\0' && c == comment) {
        skip_line();
      } else {
        return;
      }
    }
  }
  bool at_line_end() const { return at_end() || bytes_[position_] == '\n'; }
  // Moves past the next newline (or to the end).
  void skip_line() {
    const std::size_t newline = bytes_.find('\n', position_);
    position_ = newline == std::string_view::npos ? bytes_.size() : newline + 1;
  }
  // The rest of this line, without the newline and trailing blanks; moves past it.
  std::string_view rest_of_line() {
    const std::size_t start = position_;
    std::size_t end = bytes_.find('\n', position_);
    if (end == std::string_view::npos) end = bytes_.size();
    position_ = std::min(end + 1, bytes_.size());
    while (end > start && is_space(bytes_[end - 1])) --end;
    return bytes_.substr(start, end - start);
  }
  // The next run of non-blank characters on this line (empty at a line end).
  std::string_view word() {
    skip_blanks();
    const std::size_t start = position_;
    while (!at_end() && !is_space(bytes_[position_]) && bytes_[position_] != '\n') ++position_;
    return bytes_.substr(start, position_ - start);
  }
  std::string_view bytes(std::size_t count) {
    if (count > remaining()) fail("file ends in the middle of a record");
    const std::string_view result = bytes_.substr(position_, count);
    position_ += count;
    return result;
  }

 private:
  std::string_view bytes_;
  std::size_t position_ = 0;
};

std::string quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 40) out += "...";
  return out + "'";
}

std::optional<double> to_double(std::string_view word) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  double value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (word.empty() || end != word.data() + word.size()) return std::nullopt;
  // Out-of-range literals are reported as infinite and refused by the loader's check.
  if (error == std::errc::result_out_of_range)
    return word.front() == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
  if (error != std::errc()) return std::nullopt;
  return value;
}

std::optional<long long> to_integer(std::string_view word) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (word.empty() || error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

double read_double(std::string_view word, const char* what) {
  const auto value = to_double(word);
  if (!value) fail(std::string("expected a number for ") + what + ", found " + quoted(word));
  return *value;
}

long long read_integer(std::string_view word, const char* what) {
  const auto value = to_integer(word);
  if (!value) fail(std::string("expected an integer for ") + what + ", found " + quoted(word));
  return *value;
}

// Appends a face; `corner` values are checked against the point count at the end.
void add_corner(PolygonSoup& soup, long long index) {
  if (index < 0 || index > std::numeric_limits<int>::max())
    fail("face refers to a vertex that does not exist (" + std::to_string(index) + ")");
  soup.corners.push_back(static_cast<int>(index));
}
void close_face(PolygonSoup& soup) {
  if (soup.corners.size() > max_count) fail("too many face corners");
  soup.face_offsets.push_back(static_cast<int>(soup.corners.size()));
}

void check_corners(const PolygonSoup& soup) {
  if (soup.points.size() > max_count) fail("too many vertices");
  for (const int corner : soup.corners)
    if (static_cast<std::size_t>(corner) >= soup.points.size())
      fail("face refers to a vertex that does not exist (" + std::to_string(corner) + " of " +
           std::to_string(soup.points.size()) + ")");
}

// ---------------------------------------------------------------- OFF

PolygonSoup parse_off(std::string_view bytes) {
  Cursor in(bytes);
  in.skip_whitespace('#');
  const std::size_t header_start = in.position();
  std::string_view keyword = in.word();
  if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF") {
    const std::string_view prefix = keyword.substr(0, keyword.size() - 3);
    if (prefix.find_first_of("4n") != std::string_view::npos)
      fail("OFF variant " + quoted(keyword) + " (only 3D OFF is read)");
    if (prefix.find_first_not_of("STCN") != std::string_view::npos)
      fail("not an OFF header: " + quoted(keyword));
    in.skip_blanks();
    const std::size_t after_keyword = in.position();
    if (in.word() == "BINARY") fail("binary OFF is not supported (write it as text)");
    in.seek(after_keyword);
  } else {
    in.seek(header_start);  // the keyword is optional
  }
  long long counts[3] = {};
  for (long long& count : counts) {
    in.skip_whitespace('#');
    count = read_integer(in.word(), "the vertex, face and edge counts of the OFF header");
    if (count < 0) fail("negative count in the OFF header");
  }
  in.skip_line();
  const long long vertices = counts[0], faces = counts[1];
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face at least 4 ("1 0\n").
  if (vertices > static_cast<long long>(in.remaining() / 6 + 1) ||
      faces > static_cast<long long>(in.remaining() / 4 + 1) ||
      vertices * 6 + faces * 4 > static_cast<long long>(in.remaining()) + 8)
    fail("header promises " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
         " faces but the file is only " + std::to_string(bytes.size()) + " bytes");
  PolygonSoup soup;
  soup.points.reserve(vertices);
  soup.face_offsets.reserve(faces + 1);
  soup.corners.reserve(faces * 3);
  for (long long v = 0; v < vertices; ++v) {
    in.skip_whitespace('#');
    if (in.at_end()) fail("file ends after " + std::to_string(v) + " of the vertices");
    std::array<double, 3> p{};
    for (double& coordinate : p) coordinate = read_double(in.word(), "a vertex coordinate");
    soup.points.push_back(p);
    in.skip_line();  // colours, normals or texture coordinates
  }
  for (long long f = 0; f < faces; ++f) {
    in.skip_whitespace('#');
    if (in.at_end()) fail("file ends after " + std::to_string(f) + " of the faces");
    const long long corners = read_integer(in.word(), "the corner count of a face");
    if (corners < 1 || corners > static_cast<long long>(in.remaining() / 2 + 1))
      fail("face with " + std::to_string(corners) + " corners");
    for (long long k = 0; k < corners; ++k) {
      const std::string_view word = in.word();
      if (word.empty()) fail("face line ends before its " + std::to_string(corners) + " corners");
      add_corner(soup, read_integer(word, "a face corner"));
    }
    close_face(soup);
    in.skip_line();  // face colour
  }
  check_corners(soup);
  return soup;
}

// ---------------------------------------------------------------- OBJ

PolygonSoup parse_obj(std::string_view bytes) {
  Cursor in(bytes);
  PolygonSoup soup;
  while (!in.at_end()) {
    const std::string_view keyword = in.word();
    if (keyword == "v") {
      std::array<double, 3> p{};
      for (double& coordinate : p) coordinate = read_double(in.word(), "a vertex coordinate");
      if (soup.points.size() >= max_count) fail("too many vertices");
      soup.points.push_back(p);
    } else if (keyword == "f") {
      for (std::string_view word = in.word(); !word.empty(); word = in.word()) {
        // "i", "i/t", "i//n" or "i/t/n": the vertex is the first number; negative numbers
        // count back from the last vertex read so far.
        const long long index = read_integer(word.substr(0, word.find('/')), "a face corner");
        if (index == 0) fail("face corner 0 (OBJ numbers vertices from 1)");
        add_corner(soup,
                   index > 0 ? index - 1 : static_cast<long long>(soup.points.size()) + index);
      }
      close_face(soup);
    }
    in.skip_line();  // the rest of a v line (w, colours) and every other statement
  }
  check_corners(soup);
  return soup;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> ply_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::int8;
  if (name == "uchar" || name == "uint8") return PlyType::uint8;
  if (name == "short" || name == "int16") return PlyType::int16;
  if (name == "ushort" || name == "uint16") return PlyType::uint16;
  if (name == "int" || name == "int32") return PlyType::int32;
  if (name == "uint" || name == "uint32") return PlyType::uint32;
  if (name == "float" || name == "float32") return PlyType::float32;
  if (name == "double" || name == "float64") return PlyType::float64;
  return std::nullopt;
}

std::size_t size_of(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 1;
}

bool is_integer(PlyType type) {
  return type != PlyType::float32 && type != PlyType::float64;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // the item type for a list
  std::optional<PlyType> list_count_type;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, little_endian, big_endian };

// Reads one binary scalar as a double (every PLY scalar fits a double exactly).
template <typename T>
double load_scalar(const char* data, bool swap) {
  T value;
  std::memcpy(&value, data, sizeof value);
  if (swap && sizeof value > 1) {
    auto bits = std::bit_cast<std::array<unsigned char, sizeof value>>(value);
    std::reverse(bits.begin(), bits.end());
    value = std::bit_cast<T>(bits);
  }
  return static_cast<double>(value);
}

double decode(PlyType type, const char* data, bool swap) {
  switch (type) {
    case PlyType::int8:
      return load_scalar<std::int8_t>(data, swap);
    case PlyType::uint8:
      return load_scalar<std::uint8_t>(data, swap);
    case PlyType::int16:
      return load_scalar<std::int16_t>(data, swap);
    case PlyType::uint16:
      return load_scalar<std::uint16_t>(data, swap);
    case PlyType::int32:
      return load_scalar<std::int32_t>(data, swap);
    case PlyType::uint32:
      return load_scalar<std::uint32_t>(data, swap);
    case PlyType::float32:
      return load_scalar<float>(data, swap);
    case PlyType::float64:
      return load_scalar<double>(data, swap);
  }
  return 0;
}

class PlyValues {
 public:
  PlyValues(Cursor& in, PlyEncoding encoding) : in_(in), encoding_(encoding) {}

  double scalar(PlyType type) {
    if (encoding_ == PlyEncoding::ascii) {
      in_.skip_whitespace();
      const std::string_view word = in_.word();
      if (word.empty()) fail("file ends in the middle of the PLY data");
      return is_integer(type) ? static_cast<double>(read_integer(word, "an integer PLY property"))
                              : read_double(word, "a PLY property");
    }
    const std::string_view raw = in_.bytes(size_of(type));
    return decode(type, raw.data(), swap());
  }

  // A list length or index: an integer in int range.
  long long integer(PlyType type, const char* what) {
    const double value = scalar(type);
    if (!(value >= 0 && value <= std::numeric_limits<int>::max()))
      fail(std::string("bad ") + what + " in the PLY data");
    return static_cast<long long>(value);
  }

  std::size_t smallest_value_bytes(PlyType type) const {
    return encoding_ == PlyEncoding::ascii ? 2 : size_of(type);
  }

 private:
  bool swap() const {
    const bool little = std::endian::native == std::endian::little;
    return (encoding_ == PlyEncoding::little_endian) != little;
  }
  Cursor& in_;
  PlyEncoding encoding_;
};

PolygonSoup parse_ply(std::string_view bytes) {
  Cursor in(bytes);
  if (in.rest_of_line() != "ply") fail("not a PLY file (no 'ply' line)");
  std::optional<PlyEncoding> encoding;
  std::vector<PlyElement> elements;
  for (;;) {
    if (in.at_end()) fail("PLY header has no end_header line");
    Cursor line(in.rest_of_line());
    const std::string_view keyword = line.word();
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      const std::string_view name = line.word();
      if (name == "ascii")
        encoding = PlyEncoding::ascii;
      else if (name == "binary_little_endian")
        encoding = PlyEncoding::little_endian;
      else if (name == "binary_big_endian")
        encoding = PlyEncoding::big_endian;
      else
        fail("unknown PLY format " + quoted(name));
    } else if (keyword == "element") {
      PlyElement element;
      element.name = line.word();
      element.count = read_integer(line.word(), "an element count");
      if (element.count < 0 || static_cast<std::size_t>(element.count) > max_count)
        fail("bad count for PLY element '" + element.name + "'");
      elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (elements.empty()) fail("PLY property before any element");
      PlyProperty property;
      std::string_view type_name = line.word();
      if (type_name == "list") {
        const auto count_type = ply_type(line.word());
        if (!count_type || !is_integer(*count_type))
          fail("PLY list whose length is not an integer type");
        property.list_count_type = count_type;
        type_name = line.word();
      }
      const auto type = ply_type(type_name);
      if (!type) fail("unknown PLY property type " + quoted(type_name));
      property.type = *type;
      property.name = line.word();
      elements.back().properties.push_back(std::move(property));
    } else {
      fail("unknown PLY header line " + quoted(keyword));
    }
  }
  if (!encoding) fail("PLY header has no format line");

  PolygonSoup soup;
  PlyValues values(in, *encoding);
  bool seen_vertices = false;
  for (const PlyElement& element : elements) {
    // Every record takes at least its scalars and list lengths: bound the count by the bytes
    // left before reserving anything.
    std::size_t smallest_record = 0;
    for (const PlyProperty& property : element.properties)
      smallest_record +=
          values.smallest_value_bytes(property.list_count_type.value_or(property.type));
    if (smallest_record > 0 &&
        static_cast<std::size_t>(element.count) > in.remaining() / smallest_record + 1)
      fail("header promises " + std::to_string(element.count) + " of element '" + element.name +
           "' but the file is only " + std::to_string(bytes.size()) + " bytes");

    if (element.properties.empty()) continue;
    const bool vertex = element.name == "vertex" && !seen_vertices;
    const bool face = element.name == "face";
    int coordinate_of[3] = {-1, -1, -1};
    int index_list = -1;
    for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
      const PlyProperty& property = element.properties[p];
      if (vertex && !property.list_count_type) {
        if (property.name == "x") coordinate_of[0] = p;
        if (property.name == "y") coordinate_of[1] = p;
        if (property.name == "z") coordinate_of[2] = p;
      }
      if (face && property.list_count_type &&
          (property.name == "vertex_indices" || property.name == "vertex_index") && index_list < 0)
        index_list = p;
    }
    if (vertex) {
      seen_vertices = true;
      for (const int p : coordinate_of)
        if (p < 0) fail("PLY vertex element without x, y and z");
      soup.points.reserve(element.count);
    }
    if (face) {
      if (index_list < 0) fail("PLY face element without a vertex_indices list");
      if (!is_integer(element.properties[index_list].type))
        fail("PLY face indices are not of an integer type");
      soup.face_offsets.reserve(element.count + 1);
    }
    for (long long record = 0; record < element.count; ++record) {
      std::array<double, 3> point{};
      for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.list_count_type) {
          const long long length = values.integer(*property.list_count_type, "list length");
          if (static_cast<std::size_t>(length) >
              in.remaining() / values.smallest_value_bytes(property.type) + 1)
            fail("PLY list longer than the rest of the file");
          for (long long k = 0; k < length; ++k) {
            if (p == index_list)
              add_corner(soup, values.integer(property.type, "face index"));
            else
              values.scalar(property.type);
          }
          if (p == index_list) close_face(soup);
        } else {
          const double value = values.scalar(property.type);
          for (int axis = 0; axis < 3; ++axis)
            if (vertex && p == coordinate_of[axis]) point[axis] = value;
        }
      }
      if (vertex) soup.points.push_back(point);
    }
  }
  if (!seen_vertices) fail("PLY file without a vertex element");
  check_corners(soup);
  return soup;
}

// ---------------------------------------------------------------- STL

PolygonSoup parse_binary_stl(std::string_view bytes, std::size_t triangles) {
  PolygonSoup soup;
  soup.points.reserve(3 * triangles);
  soup.corners.reserve(3 * triangles);
  soup.face_offsets.reserve(triangles + 1);
  const bool swap = std::endian::native != std::endian::little;
  for (std::size_t t = 0; t < triangles; ++t) {
    const char* record = bytes.data() + 84 + 50 * t;
    for (int corner = 0; corner < 3; ++corner) {
      std::array<double, 3> p{};
      for (int axis = 0; axis < 3; ++axis)
        p[axis] = decode(PlyType::float32, record + 12 + 12 * corner + 4 * axis, swap);
      add_corner(soup, static_cast<long long>(soup.points.size()));
      soup.points.push_back(p);
    }
    close_face(soup);
  }
  return soup;
}

PolygonSoup parse_ascii_stl(std::string_view bytes) {
  Cursor in(bytes);
  PolygonSoup soup;
  bool in_facet = false;
  while (!in.at_end()) {
    in.skip_whitespace();
    const std::string_view keyword = in.word();
    if (keyword == "solid" || keyword == "endsolid") {
      in.skip_line();  // the solid's name
    } else if (keyword == "facet") {
      if (in_facet) fail("STL facet inside a facet");
      in_facet = true;
      in.skip_line();  // the normal: recomputed from the winding
    } else if (keyword == "vertex") {
      if (!in_facet) fail("STL vertex outside a facet");
      std::array<double, 3> p{};
      for (double& coordinate : p) coordinate = read_double(in.word(), "a vertex coordinate");
      if (soup.points.size() >= max_count) fail("too many vertices");
      add_corner(soup, static_cast<long long>(soup.points.size()));
      soup.points.push_back(p);
    } else if (keyword == "endfacet") {
      if (!in_facet) fail("STL endfacet without a facet");
      in_facet = false;
      close_face(soup);
    } else if (keyword == "outer" || keyword == "endloop" || keyword.empty()) {
      in.skip_line();
    } else {
      fail("unexpected word " + quoted(keyword) + " in an ASCII STL file");
    }
  }
  if (in_facet) fail("STL file ends inside a facet");
  return soup;
}

PolygonSoup parse_stl(std::string_view bytes) {
  // Binary STL: 80-byte header, a little-endian triangle count, 50 bytes per triangle. Its
  // header may begin with "solid" too, so the exact size decides first.
  if (bytes.size() >= 84) {
    std::uint32_t triangles = 0;
    std::memcpy(&triangles, bytes.data() + 80, 4);
    if (std::endian::native != std::endian::little)
      triangles = static_cast<std::uint32_t>(decode(PlyType::uint32, bytes.data() + 80, true));
    if (84 + 50 * static_cast<std::uint64_t>(triangles) == bytes.size())
      return parse_binary_stl(bytes, triangles);
  }
  Cursor probe(bytes);
  probe.skip_whitespace();
  if (probe.word() == "solid") return parse_ascii_stl(bytes);
  if (bytes.size() >= 84) fail("binary STL whose triangle count does not match the file size");
  fail("not an STL file");
}

}  // namespace

PolygonSoup parse_polygon_soup(std::string_view bytes, SoupFormat format) {
  switch (format) {
    case SoupFormat::off:
      return parse_off(bytes);
    case SoupFormat::obj:
      return parse_obj(bytes);
    case SoupFormat::ply:
      return parse_ply(bytes);
    case SoupFormat::stl:
      return parse_stl(bytes);
  }
  fail("unknown format");
}

}  // namespace isopart
