// Loading one YAML document with every defect located by line.
#include "model/config/yaml_input.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <map>
#include <sstream>

#include "model/config/quoting.hpp"

namespace we::config {
namespace {

class Checker {
 public:
  Checker(const std::string& text, const std::string& origin)
      : text_(text), file_(shown(origin, kShownPath)), nodes_(2 * text.size() + 16), budget_(nodes_) {}

  YamlInputError fail(int line, const std::string& what) const {
    return YamlInputError(fmt::format("{}:{}: {}", file_, line, what));
  }

  // 1-based line of byte `pos`.
  int line_of(std::size_t pos) const {
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
  }

  // The `---` that opens the document yaml-cpp places at 0-based `line` (its node may sit below it).
  int separator_line(int line) const {
    int found = line + 1;
    std::size_t pos = 0;
    for (int at = 0; at <= line; ++at) {
      if (text_.compare(pos, 3, "---") == 0) found = at + 1;
      pos = text_.find('\n', pos);
      if (pos == std::string::npos) break;
      ++pos;
    }
    return found;
  }

  // Every map's keys distinct, at any depth. A document holds at most about two nodes a byte, so a
  // walk past that is aliases expanding (a "billion laughs"), refused before any reader follows them.
  void keys(const YAML::Node& n, const std::string& path) {
    if (budget_-- == 0)
      throw fail(n.Mark().line + 1,
                 fmt::format("{}aliases expand past {} nodes; expected a document without alias bombs",
                             path.empty() ? "" : shown(path) + ": ", nodes_));
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) keys(n[i], fmt::format("{}[{}]", path, i));
    } else if (n.IsMap()) {
      std::map<std::string, int> seen;  // key -> its line
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) continue;  // the readers refuse a map or list as a key
        const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
        const int line = kv.first.Mark().line + 1;
        const auto [first, fresh] = seen.emplace(kv.first.Scalar(), line);
        if (!fresh)
          throw fail(line, fmt::format("{}: given a second time (first at line {}); expected each key once", shown(key),
                                       first->second));
        keys(kv.second, key);
      }
    }
  }

 private:
  const std::string& text_;
  const std::string file_;
  const std::size_t nodes_;
  std::size_t budget_;
};

// Counts a text's documents, up to two: yaml-cpp's LoadAll never ends on some malformed inputs
// (found by fuzzing: each call of the parser yields one more empty document, memory grows), so
// the documents are counted by a parser that is stopped at the second, and the first is loaded.
class DocumentCounter : public YAML::EventHandler {
 public:
  int started = 0;
  YAML::Mark second;
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++started == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node load_document(const std::string& text, const std::string& origin) {
  Checker check(text, origin);
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw check.fail(check.line_of(nul), "a NUL byte; expected text");
  YAML::Node doc;
  int documents = 0;
  DocumentCounter counter;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw check.fail(e.mark.line + 1, fmt::format("malformed YAML: {}", e.msg));
  }
  if (documents > 1) {
    const int line = counter.started > 1 ? counter.second.line : 0;
    const bool separated = text.rfind("---", 0) == 0 || text.find("\n---") != std::string::npos;
    if (!separated)
      throw check.fail(line + 1, "malformed YAML: the parser cannot read past here; expected one document");
    throw check.fail(check.separator_line(line), "---: a second YAML document; expected one");
  }
  check.keys(doc, "");
  return doc;
}

}  // namespace we::config
