#include "vsrrt/robot/collada_limits.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <vector>

#include <tinyxml2.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// A character as a message shows it: itself when printable, else \xNN.
std::string Printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  return std::isprint(u) ? std::string(1, c) : fmt::format("\\x{:02X}", unsigned(u));
}

bool IsListSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The number of integers in `text`, a list of -?[0-9]+ separated by spaces; -1 at anything else, with
// the offending character in *bad.
long CountIntegers(const char* text, char* bad) {
  long n = 0;
  for (const char* c = text; *c != 0;) {
    if (IsListSpace(*c)) {
      ++c;
      continue;
    }
    if (*c == '-' || *c == '+') ++c;
    if (!std::isdigit(static_cast<unsigned char>(*c))) {
      *bad = *c;
      return -1;
    }
    while (std::isdigit(static_cast<unsigned char>(*c))) ++c;
    ++n;
  }
  return n;
}

// Whether `name` is one of `names`.
bool IsOneOf(const char* name, std::initializer_list<const char*> names) {
  return std::any_of(names.begin(), names.end(), [&](const char* n) { return std::strcmp(n, name) == 0; });
}

bool IsPrimitive(const char* name) {
  return IsOneOf(name, {"lines", "linestrips", "polygons", "polylist", "triangles", "trifans", "tristrips"});
}

bool IsIndexList(const char* name) { return IsOneOf(name, {"p", "vcount", "v", "h"}); }

class ColladaChecker {
 public:
  ColladaChecker(const std::string& path, std::size_t file_size) : path_(path), file_size_(file_size) {}

  // First pass: the sizes, index lists and primitives, and the arrays' declared counts by id.
  void Check(const tinyxml2::XMLElement& e) {
    CheckSizeAttributes(e);
    if (IsIndexList(e.Name())) IndexCount(e);
    if (IsPrimitive(e.Name())) CheckPrimitive(e);
    const char* id = e.Attribute("id");
    if (id != nullptr && IsArray(e.Name())) arrays_[id] = Size(e, "count");
  }

  // Second pass: an <accessor> reads offset + (count - 1) x stride + its params' values of its array;
  // assimp 5.2 does not check them against the array (one without a `count` is empty: a null read).
  void CheckAccessor(const tinyxml2::XMLElement& e) const {
    if (std::strcmp(e.Name(), "accessor") != 0) return;
    const char* source = e.Attribute("source");
    if (source == nullptr || source[0] != '#') return;
    const auto array = arrays_.find(source + 1);
    if (array == arrays_.end()) return;  // assimp refuses what it cannot resolve
    const std::uint64_t count = Size(e, "count");
    if (count == 0) return;
    std::uint64_t params = 0;
    for (const tinyxml2::XMLElement* c = e.FirstChildElement("param"); c != nullptr; c = c->NextSiblingElement("param"))
      ++params;
    const std::uint64_t stride = e.Attribute("stride") != nullptr ? Size(e, "stride") : 1;
    // Each term is at most about the file's size (Size), so the sum does not overflow.
    const std::uint64_t last = Size(e, "offset") + (count - 1) * stride + std::max<std::uint64_t>(1, params);
    if (last > array->second)
      Throw("mesh file '{}' line {}: <accessor source=\"{}\" count=\"{}\"> reads {} values of an array of {}", path_,
            e.GetLineNum(), source, count, last, array->second);
  }

 private:
  static bool IsArray(const char* name) {
    return IsOneOf(name, {"float_array", "int_array", "bool_array", "Name_array", "IDREF_array", "SIDREF_array",
                          "token_array"});
  }

  // `count`, `stride`, `offset` and `set` are sizes or indices: none can exceed the file's length.
  void CheckSizeAttributes(const tinyxml2::XMLElement& e) const {
    for (const char* name : {"count", "stride", "offset", "set"}) (void)Size(e, name);
  }

  // The attribute `name` of `e` (0 when absent), digits only and at most the file's length.
  std::uint64_t Size(const tinyxml2::XMLElement& e, const char* name) const {
    const char* value = e.Attribute(name);
    if (value == nullptr) return 0;
    std::uint64_t v = 0;
    const char* c = value;
    for (; std::isdigit(static_cast<unsigned char>(*c)) && v <= file_size_; ++c) v = 10 * v + std::uint64_t(*c - '0');
    if (c == value || (*c != 0 && !std::isdigit(static_cast<unsigned char>(*c))))
      Throw("mesh file '{}' line {}: <{} {}=\"{}\"> is not a non-negative integer", path_, e.GetLineNum(), e.Name(),
            name, value);
    if (v > file_size_)
      Throw("mesh file '{}' line {}: <{} {}=\"{}\"> is more than a file of {} bytes can hold", path_, e.GetLineNum(),
            e.Name(), name, value, file_size_);
    return v;
  }

  long IndexCount(const tinyxml2::XMLElement& e) const {
    const char* text = e.GetText();
    if (text == nullptr) return 0;
    char bad = 0;
    const long n = CountIntegers(text, &bad);
    if (n < 0)
      Throw("mesh file '{}' line {}: <{}> must hold integers separated by spaces, not '{}'", path_, e.GetLineNum(),
            e.Name(), Printable(bad));
    return n;
  }

  // assimp reserves (the indices its primitives declare) x (1 + the largest input offset) indices before it
  // reads them: triangles 3 and lines 2 per `count`, a polylist the sum of its <vcount>.
  void CheckPrimitive(const tinyxml2::XMLElement& e) const {
    CheckPrimitiveCount(e);
    std::uint64_t declared = Size(e, "count");
    if (std::strcmp(e.Name(), "triangles") == 0) declared *= 3;
    else if (std::strcmp(e.Name(), "lines") == 0) declared *= 2;
    else if (std::strcmp(e.Name(), "polylist") == 0) declared = VcountSum(e);
    else return;
    std::uint64_t offsets = 1;
    for (const tinyxml2::XMLElement* c = e.FirstChildElement("input"); c != nullptr; c = c->NextSiblingElement("input")) {
      offsets = std::max(offsets, Size(*c, "offset") + 1);
    }
    // declared and offsets are each at most about the file's size (CheckSizeAttributes, VcountSum).
    if (declared > file_size_ / offsets)
      Throw("mesh file '{}' line {}: <{}> declares {} indices for each of {} interleaved inputs, more than a file of {} "
            "bytes can hold",
            path_, e.GetLineNum(), e.Name(), declared, offsets, file_size_);
  }

  // assimp 5.2 (built with its assertions, as Debian's is) aborts the process unless the primitives its <p>
  // lists hold are the declared `count`: a <triangles> or <polylist> keeps all its primitives in one <p>, a
  // <polygons> one polygon per <p> (a fuzz finding: <triangles count="4"> without indices).
  void CheckPrimitiveCount(const tinyxml2::XMLElement& e) const {
    const bool one_list = std::strcmp(e.Name(), "triangles") == 0 || std::strcmp(e.Name(), "polylist") == 0;
    if (!one_list && std::strcmp(e.Name(), "polygons") != 0) return;
    const std::uint64_t count = Size(e, "count");
    std::uint64_t lists = 0;  // <p> elements holding indices (assimp skips empty ones)
    for (const tinyxml2::XMLElement* c = e.FirstChildElement("p"); c != nullptr; c = c->NextSiblingElement("p"))
      lists += IndexCount(*c) > 0;
    const std::uint64_t primitives = one_list ? (count > 0 ? lists * count : 0) : lists;
    if (primitives != count)
      Throw("mesh file '{}' line {}: <{} count=\"{}\"> has {} <p> lists of indices: {} primitives", path_,
            e.GetLineNum(), e.Name(), count, lists, primitives);
  }

  // The sum of a polylist's <vcount> values, capped just above the file's size.
  std::uint64_t VcountSum(const tinyxml2::XMLElement& e) const {
    const tinyxml2::XMLElement* vcount = e.FirstChildElement("vcount");
    if (vcount == nullptr || vcount->GetText() == nullptr) return 0;
    IndexCount(*vcount);  // integers only
    std::uint64_t sum = 0;
    for (const char* c = vcount->GetText(); *c != 0 && sum <= file_size_;) {
      if (!std::isdigit(static_cast<unsigned char>(*c))) {
        ++c;
        continue;
      }
      std::uint64_t v = 0;
      while (std::isdigit(static_cast<unsigned char>(*c)) && v <= file_size_) v = 10 * v + std::uint64_t(*c++ - '0');
      while (std::isdigit(static_cast<unsigned char>(*c))) ++c;
      sum += v;
    }
    return sum;
  }

  const std::string& path_;
  std::size_t file_size_;
  std::map<std::string, std::uint64_t> arrays_;  // declared count by id
};

// Calls visit(e) on every element of `doc`, depth first without recursion: the depth is the file's to choose.
template <typename Visit>
void ForEachElement(const tinyxml2::XMLDocument& doc, Visit visit) {
  std::vector<const tinyxml2::XMLElement*> stack;
  if (doc.RootElement() != nullptr) stack.push_back(doc.RootElement());
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    visit(*e);
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement())
      stack.push_back(c);
  }
}

}  // namespace

bool LooksLikeCollada(const std::string& path, const std::string& text) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".dae" || text.substr(0, 4096).find("<COLLADA") != std::string::npos;
}

void CheckColladaLimits(const std::string& text, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    Throw("mesh file '{}' is not well-formed XML (line {}): {}", path, doc.ErrorLineNum(), doc.ErrorStr());
  ColladaChecker checker(path, text.size());
  ForEachElement(doc, [&](const tinyxml2::XMLElement& e) { checker.Check(e); });
  ForEachElement(doc, [&](const tinyxml2::XMLElement& e) { checker.CheckAccessor(e); });
}

}  // namespace vsrrt
