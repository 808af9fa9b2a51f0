// Strict YAML configuration: every key read is documented and marked; keys nobody read, wrong
// types and bad values are InputErrors with file:line:column.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "io/io.hpp"

namespace symgrasp::io {

struct ConfigSection::State {
  fs::path file;
  std::string source;  // file name, or the name given to load_string
  std::string text;    // the YAML as read
  YAML::Node root;
  std::set<std::string> consumed;
  std::vector<KeyDoc> docs;
};

struct ConfigSection::Impl {
  std::shared_ptr<State> state;
  YAML::Node node;  // a map (or null for an absent section), or a scalar list item
  std::string path;
  YAML::Mark mark;
};

namespace {

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// "objects[3].units" -> "objects[].units": documentation is per key, not per list item.
std::string generic_path(const std::string& p) {
  std::string out;
  bool in_index = false;
  for (char c : p) {
    if (c == '[') { in_index = true; out += "[]"; continue; }
    if (c == ']') { in_index = false; continue; }
    if (!in_index) out += c;
  }
  return out;
}

// The value of `key` in a mapping, undefined when absent (const access never inserts).
YAML::Node lookup_key(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& m = map;
  return m[key];
}

std::string format_mark(const std::string& source, const YAML::Mark& m) {
  if (m.line < 0) return source;
  return fmt::format("{}:{}:{}", source, m.line + 1, m.column + 1);
}

// Checks YAML's event stream (linear in the text: aliases are not expanded) for what yaml-cpp's
// node API accepts silently: a key given twice in one mapping (the node API returns the first and
// drops the second), keys that are not plain scalars, and a second document ('---') that Load
// would ignore.
class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(const std::string& source) : source_(source) {}
  int documents = 0;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents > 1)
      throw InputError(fmt::format("{}: a second YAML document ('---'): a configuration is one document",
                                   format_mark(source_, mark)));
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, nullptr, "an alias (*name)"); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& text) override {
    value(mark, &text);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    value(mark, nullptr, "a list");
    stack_.push_back({false, true, {}});
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    value(mark, nullptr, "a mapping");
    stack_.push_back({true, true, {}});
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Frame {
    bool map;
    bool expect_key;
    std::map<std::string, YAML::Mark> keys;
  };
  // One node at `mark`: a key or a value of the innermost mapping, or a list item.
  void value(const YAML::Mark& mark, const std::string* scalar, const char* what = "an empty key") {
    if (stack_.empty() || !stack_.back().map) return;
    Frame& f = stack_.back();
    if (!f.expect_key) {
      f.expect_key = true;
      return;
    }
    if (!scalar)
      throw InputError(fmt::format("{}: a key must be a plain name, found {}", format_mark(source_, mark), what));
    const auto [it, fresh] = f.keys.emplace(*scalar, mark);
    if (!fresh)
      throw InputError(fmt::format("{}: key '{}' appears twice in one mapping (first at line {})",
                                   format_mark(source_, mark), *scalar, it->second.line + 1));
    f.expect_key = false;
  }
  const std::string& source_;
  std::vector<Frame> stack_;
};

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

}  // namespace

ConfigSection::ConfigSection(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigSection::ConfigSection(const ConfigSection& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ConfigSection& ConfigSection::operator=(const ConfigSection& o) {
  impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
ConfigSection::~ConfigSection() = default;

ConfigSection ConfigSection::load_string(const std::string& text, const std::string& source) {
  auto state = std::make_shared<State>();
  state->source = source;
  state->text = text;
  try {
    std::istringstream events(text);
    YAML::Parser parser(events);
    StructureCheck check(source);
    while (parser.HandleNextDocument(check)) {
    }
    state->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: YAML syntax error: {}", format_mark(source, e.mark), e.msg));
  }
  if (state->root.IsNull()) throw InputError(source + ": the configuration is empty");
  if (!state->root.IsMap())
    throw InputError(fmt::format("{}: the top level must be a mapping of keys, found {}",
                                 format_mark(source, state->root.Mark()), describe(state->root)));
  auto impl = std::make_unique<Impl>();
  impl->state = state;
  impl->node = state->root;
  impl->mark = state->root.Mark();
  return ConfigSection(std::move(impl));
}

ConfigSection ConfigSection::load_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": configuration file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": not a regular file");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw InputError(path.string() + ": cannot read the configuration file");
  ConfigSection c = load_string(ss.str(), path.string());
  c.impl_->state->file = path;
  return c;
}

const fs::path& ConfigSection::file() const { return impl_->state->file; }

fs::path ConfigSection::directory() const {
  const fs::path& f = impl_->state->file;
  return f.empty() ? fs::current_path() : fs::absolute(f).parent_path();
}

std::string ConfigSection::path() const { return impl_->path; }

bool ConfigSection::has(const std::string& key) const { return lookup_key(impl_->node, key).IsDefined(); }

void ConfigSection::skip(const std::string& key) const {
  const YAML::Node node = lookup_key(impl_->node, key);
  if (!node.IsDefined()) return;
  auto& consumed = impl_->state->consumed;
  std::function<void(const YAML::Node&, const std::string&)> mark = [&](const YAML::Node& n, const std::string& p) {
    consumed.insert(p);
    if (n.IsMap())
      for (const auto& kv : n) mark(kv.second, join_path(p, kv.first.Scalar()));
    else if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) mark(n[i], fmt::format("{}[{}]", p, i));
  };
  mark(node, join_path(impl_->path, key));
}

std::vector<std::string> ConfigSection::keys() const {
  std::vector<std::string> k;
  if (impl_->node.IsMap())
    for (const auto& kv : impl_->node) k.push_back(kv.first.Scalar());
  return k;
}

std::string ConfigSection::location(const std::string& key) const {
  const std::string& src = impl_->state->source;
  if (!key.empty() && impl_->node.IsMap())
    for (const auto& kv : impl_->node)
      if (kv.first.Scalar() == key) return format_mark(src, kv.first.Mark());
  return format_mark(src, impl_->mark);
}

void ConfigSection::fail(const std::string& key, const std::string& message) const {
  const std::string p = key.empty() ? impl_->path : join_path(impl_->path, key);
  throw InputError(fmt::format("{}: key '{}': {}", location(key), p, message));
}

#define SYMGRASP_CONFIG_READ(key, fallback_text, doc)                                       \
  const std::string full = join_path(impl_->path, key);                                     \
  impl_->state->consumed.insert(full);                                                      \
  {                                                                                         \
    auto& docs = impl_->state->docs;                                                        \
    const std::string generic = generic_path(full);                                         \
    if (std::none_of(docs.begin(), docs.end(), [&](const KeyDoc& d) { return d.path == generic; })) \
      docs.push_back({generic, fallback_text, doc});                                        \
  }                                                                                         \
  const YAML::Node value = lookup_key(impl_->node, key);                                   \
  const bool present = value.IsDefined();                                                   \
  if (present && value.IsNull()) fail(key, "has no value (remove the key to use the default)");

double ConfigSection::number(const std::string& key, double fallback, const std::string& doc, double min,
                             double max) const {
  SYMGRASP_CONFIG_READ(key, fmt::format("{}", fallback), doc)
  if (!present) return fallback;
  if (!value.IsScalar()) fail(key, "expected a number, found " + describe(value));
  double v;
  try {
    v = value.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, found " + describe(value));
  }
  if (!std::isfinite(v)) fail(key, "expected a finite number, found " + describe(value));
  if (v < min || v > max) fail(key, fmt::format("value {} is outside [{}, {}]", v, min, max));
  return v;
}

long ConfigSection::integer(const std::string& key, long fallback, const std::string& doc, long min,
                            long max) const {
  SYMGRASP_CONFIG_READ(key, std::to_string(fallback), doc)
  if (!present) return fallback;
  long v = 0;
  try {
    if (!value.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = value.as<long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, found " + describe(value));
  }
  if (v < min || v > max) fail(key, fmt::format("value {} is outside [{}, {}]", v, min, max));
  return v;
}

bool ConfigSection::boolean(const std::string& key, bool fallback, const std::string& doc) const {
  SYMGRASP_CONFIG_READ(key, fallback ? "true" : "false", doc)
  if (!present) return fallback;
  const std::string s = value.IsScalar() ? value.Scalar() : "";
  if (s == "true") return true;
  if (s == "false") return false;
  fail(key, "expected true or false, found " + describe(value));
}

std::string ConfigSection::string(const std::string& key, const std::string& fallback, const std::string& doc,
                                  const std::vector<std::string>& choices) const {
  SYMGRASP_CONFIG_READ(key, fallback.empty() ? "\"\"" : fallback, doc)
  if (!present) return fallback;
  if (!value.IsScalar()) fail(key, "expected a string, found " + describe(value));
  const std::string s = value.Scalar();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(key, "'" + s + "' is not one of: " + list);
  }
  return s;
}

std::string ConfigSection::required_string(const std::string& key, const std::string& doc,
                                           const std::vector<std::string>& choices) const {
  if (!has(key)) {
    impl_->state->docs.push_back({generic_path(join_path(impl_->path, key)), "(required)", doc});
    fail(key, "is required (" + doc + ")");
  }
  return string(key, "", doc, choices);
}

std::vector<double> ConfigSection::numbers(const std::string& key, const std::vector<double>& fallback,
                                           const std::string& doc) const {
  SYMGRASP_CONFIG_READ(key, fmt::format("[{}]", fmt::join(fallback, ", ")), doc)
  if (!present) return fallback;
  if (!value.IsSequence()) fail(key, "expected a list of numbers, found " + describe(value));
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    try {
      if (!value[i].IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      out.push_back(value[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("item {} is {}, expected a number", i + 1, describe(value[i])));
    }
    if (!std::isfinite(out.back())) fail(key, fmt::format("item {} is not finite", i + 1));
  }
  return out;
}

std::vector<Vec2> ConfigSection::points2(const std::string& key, const std::string& doc,
                                          std::size_t min_count) const {
  SYMGRASP_CONFIG_READ(key, "(required)", doc)
  if (!present) fail(key, "is required (" + doc + ")");
  if (!value.IsSequence()) fail(key, "expected a list of [a, b] pairs, found " + describe(value));
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const YAML::Node p = value[i];
    try {
      if (!p.IsSequence() || p.size() != 2) throw YAML::Exception(YAML::Mark(), "");
      out.emplace_back(p[0].as<double>(), p[1].as<double>());
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("item {} is {}, expected a pair [a, b] of numbers", i + 1, describe(p)));
    }
    if (!out.back().allFinite()) fail(key, fmt::format("item {} is not finite", i + 1));
  }
  if (out.size() < min_count) fail(key, fmt::format("needs at least {} points, found {}", min_count, out.size()));
  return out;
}

std::vector<std::string> ConfigSection::strings(const std::string& key, const std::vector<std::string>& fallback,
                                                const std::string& doc) const {
  SYMGRASP_CONFIG_READ(key, fmt::format("[{}]", fmt::join(fallback, ", ")), doc)
  if (!present) return fallback;
  if (value.IsScalar()) return {value.Scalar()};
  if (!value.IsSequence()) fail(key, "expected a list of strings, found " + describe(value));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsScalar()) fail(key, fmt::format("item {} is {}, expected a string", i + 1, describe(value[i])));
    out.push_back(value[i].Scalar());
  }
  return out;
}

fs::path ConfigSection::file_path(const std::string& key, const std::string& fallback, const std::string& doc) const {
  const std::string s = string(key, fallback, doc);
  if (s.empty()) return {};
  const fs::path p(s);
  return p.is_absolute() ? p : directory() / p;
}

ConfigSection ConfigSection::section(const std::string& key, const std::string& doc) const {
  SYMGRASP_CONFIG_READ(key, "{}", doc)
  if (present && !value.IsMap()) fail(key, "expected a mapping of keys, found " + describe(value));
  auto impl = std::make_unique<Impl>();
  impl->state = impl_->state;
  impl->node = present ? value : YAML::Node(YAML::NodeType::Null);
  impl->path = full;
  impl->mark = present ? value.Mark() : impl_->mark;
  return ConfigSection(std::move(impl));
}

std::vector<ConfigSection> ConfigSection::list(const std::string& key, const std::string& doc) const {
  SYMGRASP_CONFIG_READ(key, "[]", doc)
  std::vector<ConfigSection> items;
  if (!present) return items;
  if (!value.IsSequence()) fail(key, "expected a list, found " + describe(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const YAML::Node item = value[i];
    auto impl = std::make_unique<Impl>();
    impl->state = impl_->state;
    impl->path = fmt::format("{}[{}]", full, i);
    impl->mark = item.Mark();
    if (item.IsScalar()) {
      impl->node = item;
    } else if (item.IsMap()) {
      impl->node = item;
    } else {
      fail(key, fmt::format("item {} is {}, expected a name or a mapping", i + 1, describe(item)));
    }
    impl_->state->consumed.insert(impl->path);
    items.push_back(ConfigSection(std::move(impl)));
  }
  return items;
}

std::optional<std::string> ConfigSection::scalar() const {
  if (impl_->node.IsScalar()) return impl_->node.Scalar();
  return std::nullopt;
}

void ConfigSection::check_no_unknown_keys() const {
  const auto& st = *impl_->state;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& p) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string full = join_path(p, kv.first.Scalar());
        if (!st.consumed.count(full)) {
          std::string known;
          const std::string generic_parent = generic_path(p);
          for (const auto& d : st.docs) {
            const auto dot = d.path.rfind('.');
            const std::string parent = dot == std::string::npos ? "" : d.path.substr(0, dot);
            if (parent == generic_parent)
              known += (known.empty() ? "" : ", ") + d.path.substr(dot == std::string::npos ? 0 : dot + 1);
          }
          throw InputError(fmt::format("{}: unknown key '{}'{}", format_mark(st.source, kv.first.Mark()), full,
                                       known.empty() ? "" : " (known keys here: " + known + ")"));
        }
        walk(kv.second, full);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string item = fmt::format("{}[{}]", p, i);
        if (st.consumed.count(item)) walk(n[i], item);
      }
    }
  };
  walk(st.root, "");
}

std::vector<KeyDoc> ConfigSection::documented_keys() const { return impl_->state->docs; }

const std::string& ConfigSection::text() const { return impl_->state->text; }

}  // namespace symgrasp::io
