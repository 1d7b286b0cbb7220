#include "mesh/geo_guard.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "common/error.hpp"
#include "common/files.hpp"

namespace granfv {
namespace {

bool trusted_geo = false;

struct Token {
  enum Kind { identifier, string, punctuation } kind;
  std::string text;
  int line;
};

// gmsh's lexical rules: // and /* */ comments, "..." strings with backslash escapes.
std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> out;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      i += 2;
      while (i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/')) line += text[i++] == '\n';
      i += 2;
    } else if (c == '"') {
      const int start = line;
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        line += text[i] == '\n';
        s += text[i];
      }
      ++i;
      out.push_back({Token::string, s, start});
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      out.push_back({Token::identifier, text.substr(i, j - i), line});
      i = j;
    } else {
      out.push_back({Token::punctuation, std::string(1, c), line});
      ++i;
    }
  }
  return out;
}

// Commands refused outright, and what each does.
const char* refused(const std::string& word) {
  static const std::pair<const char*, const char*> table[] = {
      {"System", "runs a program"},        {"SystemCall", "runs a program"},
      {"NonBlockingSystemCall", "runs a program"}, {"OnelabRun", "runs a program"},
      {"Exit", "ends the process"},         {"Abort", "ends the process"},
      {"Save", "writes a file"},            {"Print", "writes a file"},
      {"CreateDir", "creates a directory"}, {"DeleteFile", "deletes a file"},
      {"RenameFile", "renames a file"},     {"Sleep", "pauses the process"},
      {"Merge", "reads a file"},            {"ShapeFromFile", "reads a file"},
      {"Plugin", "runs a post-processing plugin (some write files)"},
      {"Solver", "sets an external solver program"}};
  for (const auto& [w, what] : table)
    if (word == w) return what;
  return nullptr;
}

class Scanner {
 public:
  explicit Scanner(std::filesystem::path root) : root_(std::move(root)) {}

  void scan(const std::filesystem::path& file, int depth, const std::string& shown = "") {
    const std::string name = shown.empty() ? file.string() : shown;
    if (depth > 16) throw InputError(name, "", "Include is nested more than 16 deep (an Include cycle?)");
    require_regular_file(name, 16u << 20, "a .geo file of at most 16 MiB");
    std::ifstream f(file, std::ios::binary);
    if (!f) throw InputError(name, "", "cannot open the .geo file");
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::vector<Token> t = tokenize(text);
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i].kind != Token::identifier) continue;
      const std::string& w = t[i].text;
      const std::string where = "line " + std::to_string(t[i].line);
      if (i > 0 && t[i - 1].text == ".") continue;  // an option's name (Mesh.Algorithm), not a command
      if (const char* what = refused(w))
        throw InputError(name, where, "the command " + w + " " + what + ", which granfv does not allow in a .geo file "
                                      "(a mesh description needs none; --trust-geo allows it)");
      if (w == "Printf") {  // Printf(...) > "file" writes a file; to the log it is harmless
        for (std::size_t j = i + 1; j < t.size() && t[j].text != ";"; ++j)
          if (t[j].kind == Token::punctuation && t[j].text == ">")
            throw InputError(name, where, "Printf with > writes a file, which granfv does not allow in a .geo file (--trust-geo allows it)");
      } else if (w == "Include") {
        if (i + 2 >= t.size() || t[i + 1].kind != Token::string || t[i + 2].text != ";")
          throw InputError(name, where, "Include must name a file as one literal string, Include \"lib/file.geo\";");
        include(file, t[i + 1].text, where, depth);
      } else if (w == "DefineConstant") {
        define_constants(t, i);
      }
    }
  }

  GeoScript result;

 private:
  void include(const std::filesystem::path& from, const std::string& target, const std::string& where, int depth) {
    const std::string name = from.string();
    std::filesystem::path p(target);
    if (p.is_relative()) p = from.parent_path() / p;
    std::error_code ec;
    const std::filesystem::path real = std::filesystem::weakly_canonical(p, ec);
    const std::string r = real.string(), base = root_.string() + "/";
    if (ec || r.compare(0, base.size(), base) != 0)
      throw InputError(name, where, "Include \"" + target + "\" lies outside the .geo's folder " + root_.string() +
                                        " (granfv reads only files there; --trust-geo allows others)");
    scan(real, depth + 1);
  }

  // DefineConstant[ a = {1, Name "a"}, b = 2, ... ]: the names a user may set with -setnumber
  void define_constants(const std::vector<Token>& t, std::size_t i) {
    if (i + 1 >= t.size() || t[i + 1].text != "[") return;
    int square = 0, brace = 0;
    for (std::size_t j = i + 1; j < t.size(); ++j) {
      const std::string& s = t[j].text;
      if (t[j].kind == Token::punctuation) {
        square += (s == "[") - (s == "]");
        brace += (s == "{") - (s == "}");
        if (square == 0) return;
      } else if (t[j].kind == Token::identifier && square == 1 && brace == 0 && j + 1 < t.size() && t[j + 1].text == "=") {
        result.parameters.insert(s);
      } else if (t[j].kind == Token::identifier && s == "Name" && j + 1 < t.size() && t[j + 1].kind == Token::string) {
        const std::string& n = t[j + 1].text;
        result.parameters.insert(n.substr(n.find_last_of('/') == std::string::npos ? 0 : n.find_last_of('/') + 1));
      }
    }
  }

  std::filesystem::path root_;
};

}  // namespace

GeoScript check_geo_script(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::weakly_canonical(path, ec);
  if (ec) throw InputError(path, "", "cannot resolve the path: " + ec.message());
  Scanner scanner(file.parent_path());
  scanner.scan(file, 0, path);
  return scanner.result;
}

void set_geo_trusted(bool trusted) { trusted_geo = trusted; }
bool geo_trusted() { return trusted_geo; }

}  // namespace granfv
