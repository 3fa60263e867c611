// Test of paper/equations.md, the equation register: the code and the
// register must name the same equations, and the register must point at
// files that exist and cite what it says they implement.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ISPH_SOURCE_DIR;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Row {
  std::string id;
  std::vector<std::string> implemented_in, tested_by;
};

std::vector<std::string> paths_in(const std::string& cell) {
  std::vector<std::string> out;
  std::istringstream words(cell);
  for (std::string w; words >> w;) {
    if (w.find('/') != std::string::npos && w.find('(') == std::string::npos) out.push_back(w);
  }
  return out;
}

std::vector<Row> read_register() {
  std::vector<Row> rows;
  std::istringstream in(read_file(kRoot / "paper/equations.md"));
  const std::regex row_re(R"(^\| \(([^)]+)\) \|([^|]*)\|([^|]*)\|([^|]*)\|([^|]*)\|\s*$)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, row_re)) {
      rows.push_back({m[1].str(), paths_in(m[4].str()), paths_in(m[5].str())});
    }
  }
  return rows;
}

// Equation ids cited in one text: "Eq. (12)", "Eqs. (4)/(5)", "Eqs. (10)–(11)", "Eq. (§2a)".
std::set<std::string> cited_ids(const std::string& text) {
  std::set<std::string> ids;
  const std::regex cite_re(R"(Eqs?\. \((\d+|§[0-9.]+[a-z])\)((?:\s*(?:/|,|–|-|and)\s*\((?:\d+)\))*))");
  const std::regex more_re(R"(\((\d+)\))");
  const std::regex other_work_re(R"(\[[A-Za-z]+[0-9]{4}[a-z]?, $)");  // "[ShaoLo2003, Eq. (11)]"
  for (auto it = std::sregex_iterator(text.begin(), text.end(), cite_re); it != std::sregex_iterator();
       ++it) {
    const auto start = static_cast<std::size_t>(it->position());
    const std::string before = text.substr(start >= 20 ? start - 20 : 0, start >= 20 ? 20 : start);
    if (std::regex_search(before, other_work_re)) continue;
    ids.insert((*it)[1].str());
    const std::string tail = (*it)[2].str();
    for (auto jt = std::sregex_iterator(tail.begin(), tail.end(), more_re);
         jt != std::sregex_iterator(); ++jt) {
      ids.insert((*jt)[1].str());
    }
  }
  return ids;
}

// Property: the register parses and lists each of the paper's 28 numbered
// equations exactly once.
TEST(PaperRegister, ListsEveryNumberedEquationOnce) {
  const auto rows = read_register();
  std::map<std::string, int> count;
  for (const auto& r : rows) ++count[r.id];
  for (int n = 1; n <= 28; ++n) EXPECT_EQ(count[std::to_string(n)], 1) << "Eq. (" << n << ")";
  for (const auto& [id, c] : count) EXPECT_EQ(c, 1) << "Eq. (" << id << ") listed twice";
}

// Property: every equation cited in src/ has a row in the register.
TEST(PaperRegister, EveryCitationInSourceIsRegistered) {
  std::set<std::string> registered;
  for (const auto& r : read_register()) registered.insert(r.id);
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / "src")) {
    if (!entry.is_regular_file()) continue;
    for (const auto& id : cited_ids(read_file(entry.path()))) {
      EXPECT_TRUE(registered.count(id)) << entry.path() << " cites Eq. (" << id
                                        << ") which paper/equations.md does not list";
    }
  }
}

// Property: the files the register names exist, and each "implemented in"
// file cites the equation of its row.
TEST(PaperRegister, NamedFilesExistAndCiteTheirEquation) {
  for (const auto& r : read_register()) {
    for (const auto& p : r.implemented_in) {
      ASSERT_TRUE(fs::exists(kRoot / p)) << p << " (Eq. (" << r.id << "))";
      EXPECT_TRUE(cited_ids(read_file(kRoot / p)).count(r.id))
          << p << " is said to implement Eq. (" << r.id << ") but does not cite it";
    }
    for (const auto& p : r.tested_by) {
      EXPECT_TRUE(fs::exists(kRoot / p)) << p << " (Eq. (" << r.id << "))";
    }
  }
}

}  // namespace
