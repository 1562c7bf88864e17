// Checks the conventions of lcmtypes/*.lcm (docs/protocol.md): package hbf,
// one struct per file named like the file, utime first, a comment with
// meaning and units on every field, arrays sized by an earlier field.
#include <dirent.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

std::vector<std::string> LcmFiles() {
  std::vector<std::string> files;
  const std::string dir = std::string(HBF_SOURCE_DIR) + "/lcmtypes";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return files;
  while (dirent* entry = readdir(d)) {
    const std::string name = entry->d_name;
    if (name.size() > 4 && name.substr(name.size() - 4) == ".lcm") {
      files.push_back(dir + "/" + name);
    }
  }
  closedir(d);
  return files;
}

TEST(LcmTypesConventionTest, EveryFileFollowsTheRules) {
  const std::vector<std::string> files = LcmFiles();
  ASSERT_GE(files.size(), 9u);
  const std::regex package_re(R"(^\s*package\s+(\w+)\s*;)");
  const std::regex struct_re(R"(^\s*struct\s+(\w+))");
  const std::regex field_re(
      R"(^\s*(int8_t|int16_t|int32_t|int64_t|float|double|string|boolean|byte)\s+(\w+)(\[(\w+)\])?\s*;(.*)$)");
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> packages, structs;
    std::vector<std::string> fields;
    std::set<std::string> declared;
    bool in_struct = false;
    while (std::getline(in, line)) {
      std::smatch m;
      if (std::regex_search(line, m, package_re)) packages.push_back(m[1]);
      if (std::regex_search(line, m, struct_re)) {
        structs.push_back(m[1]);
        in_struct = true;
      }
      if (in_struct && std::regex_match(line, m, field_re)) {
        const std::string name = m[2];
        fields.push_back(name);
        EXPECT_NE(m[5].str().find("//"), std::string::npos)
            << "field '" << name << "' has no comment";
        if (m[3].matched) {
          EXPECT_TRUE(declared.count(m[4]) == 1)
              << "array '" << name << "' must be sized by an earlier field, "
              << "not '" << m[4] << "'";
        }
        declared.insert(name);
      }
    }
    ASSERT_EQ(packages.size(), 1u);
    EXPECT_EQ(packages[0], "hbf");
    ASSERT_EQ(structs.size(), 1u) << "one struct per file";
    const std::string base =
        path.substr(path.rfind('/') + 1, path.size() - path.rfind('/') - 5);
    EXPECT_EQ(structs[0], base) << "file name must equal the struct name";
    EXPECT_EQ(base.substr(base.size() - 2), "_t");
    ASSERT_FALSE(fields.empty());
    EXPECT_EQ(fields[0], "utime") << "utime must be the first field";
  }
}

}  // namespace
