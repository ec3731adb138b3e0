// Strict YAML value reading (see yaml_reader.hpp).

#include "config/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

namespace meander::yaml {

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

/// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest(const std::string& key, const std::vector<std::string>& valid) {
  std::optional<std::string> best;
  std::size_t best_distance = 3;  // suggest only near misses...
  for (const auto& v : valid) {
    const std::size_t d = edit_distance(key, v);
    // ...and never a rewrite of most of a short name ("B0" is not a misspelt "u").
    if (d < best_distance && d < key.size() && d < v.size()) {
      best_distance = d;
      best = v;
    }
  }
  return best;
}

/// What a node is, for "(got ...)" in messages.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence())
    return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " element" : " elements");
  if (n.IsMap()) return "a map";
  return "'" + n.Scalar() + "'";
}

std::string index_key(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

std::string child_key(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

namespace {

/// Where each document starts, and nothing else of the events.
class DocumentStarts : public YAML::EventHandler {
 public:
  YAML::Mark start;
  void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// The number of documents in `text`. yaml-cpp 0.7's YAML::LoadAll loops for ever (an empty
/// document after another, memory growing) on a ',' it cannot place, as in ",", "[1]," or
/// "{a: 1},": the parser reports a new document without consuming the token. Here a document
/// that starts where the previous one did is that case, and a syntax error.
std::size_t count_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  std::size_t n = 0;
  int previous = -1;
  while (parser.HandleNextDocument(starts)) {
    if (starts.start.pos == previous)
      throw YAML::ParserException(starts.start, "cannot be read from here on (a ',' outside a [...] or {...} list?)");
    previous = starts.start.pos;
    ++n;
  }
  return n;
}

/// Where the '[' or '{' that is still open at byte `pos` of `text` was opened: yaml-cpp reports
/// an unclosed flow ("end of map flow not found") at the token where it gave up, usually on the
/// next line, while the mistake is the bracket never closed. Skips quoted scalars and comments;
/// in block context a bracket counts only where a value starts (after ": ", "- ", "? " or at
/// the start of a line), so plain text like `a[1]` is no bracket. Nothing when no bracket is open.
std::optional<YAML::Mark> unclosed_flow(const std::string& text, std::size_t pos) {
  struct Open {
    char c;
    YAML::Mark mark;
  };
  std::vector<Open> stack;
  YAML::Mark at;
  at.pos = 0;
  at.line = 0;
  at.column = 0;
  bool value_start = true;  // block context: the next non-blank character may start a value
  pos = std::min(pos, text.size());
  for (std::size_t i = 0; i < pos; ++i) {
    const char c = text[i];
    auto advance = [&](char ch) {
      ++at.pos;
      if (ch == '\n') {
        ++at.line;
        at.column = 0;
      } else {
        ++at.column;
      }
    };
    const bool flow = !stack.empty();
    const bool after_blank = i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n';
    if (c == '#' && after_blank) {  // a comment, to the end of the line
      while (i < pos && text[i] != '\n') advance(text[i++]);
      if (i < pos) {
        advance(text[i]);
        value_start = true;
      }
      continue;
    }
    if ((c == '"' || c == '\'') && (flow || value_start)) {  // a quoted scalar
      advance(text[i++]);
      while (i < pos && text[i] != c) {
        if (c == '"' && text[i] == '\\' && i + 1 < pos) advance(text[i++]);
        advance(text[i++]);
      }
      if (i < pos) advance(text[i]);
      value_start = false;
      continue;
    }
    if ((c == '[' || c == '{') && (flow || value_start)) {
      stack.push_back({c, at});
    } else if ((c == ']' || c == '}') && flow) {
      stack.pop_back();
    }
    if (c == '\n') {
      value_start = true;
    } else if (!flow && c != ' ' && c != '\t') {
      // ": ", "- " and "? " open a value; anything else is plain text until the line ends
      const char next = i + 1 < text.size() ? text[i + 1] : '\n';
      value_start = (c == ':' || c == '-' || c == '?') && (next == ' ' || next == '\n' || next == '\t');
    }
    advance(c);
  }
  if (stack.empty()) return std::nullopt;
  return stack.back().mark;
}

}  // namespace

std::string read_config_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path, "", "cannot read the configuration: it is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, "", std::string("cannot read the configuration: ") +
                                    (err != 0 ? std::strerror(err) : "open failed"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "", "cannot read the configuration: read error");
  return text.str();
}

YAML::Node load_document(const std::string& text, const std::string& source,
                         const std::string& what, const std::string& empty_hint) {
  std::vector<YAML::Node> documents;
  try {
    const std::size_t n = count_documents(text);  // never YAML::LoadAll: see count_documents
    if (n == 1) documents.push_back(YAML::Load(text));
    else documents.resize(n);
  } catch (const YAML::Exception& e) {
    auto line_col = [](const YAML::Mark& m) {
      return "line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1);
    };
    std::string where, tail;
    if (!e.mark.is_null() && e.mark.line >= 0) {
      where = " at " + line_col(e.mark);
      // An unclosed [ or {: point at it, not at the next line where the parser gave up.
      if (e.msg.find("flow not found") != std::string::npos && e.mark.pos >= 0)
        if (const auto open = unclosed_flow(text, static_cast<std::size_t>(e.mark.pos))) {
          if (open->line != e.mark.line) {
            where = " at " + line_col(*open);
            tail = ": the '" + std::string(1, text[static_cast<std::size_t>(open->pos)]) +
                   "' opened here is never closed (the parser gave up at " + line_col(e.mark) + ")";
          }
        }
    }
    throw ConfigError(source, "", "YAML syntax error" + where + ": " + e.msg + tail);
  }
  if (documents.size() > 1)
    throw ConfigError(source, "",
                      "holds " + std::to_string(documents.size()) +
                          " YAML documents (separated by ---); " + what + " is one document");
  if (documents.empty() || documents[0].IsNull())
    throw ConfigError(source, "", "is empty: " + empty_hint);
  return documents[0];
}

}  // namespace meander::yaml
