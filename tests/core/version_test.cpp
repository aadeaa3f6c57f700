// The code identity (cmake/version.cmake): a clean tree is its revision; two different
// uncommitted trees get two different identities, and the same contents the same one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/io.h"
#include "test_util.h"

namespace imaginav {
namespace {

using testing::SourcePath;
using testing::TempDir;

// The identity version.cmake writes for the git tree at `repo`.
std::string Identity(const TempDir& tmp, const std::string& repo) {
  const std::string out = tmp.File("version.cpp");
  const std::string cmd = "cmake -DSRC=" + repo + " -DOUT=" + out + " -P " +
                          SourcePath("cmake/version.cmake") + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string text = ReadFile(out);
  std::remove(out.c_str());
  const size_t a = text.find("return \"") + 8;
  return text.substr(a, text.find('"', a) - a);
}

void Sh(const std::string& repo, const std::string& cmd) {
  const std::string full = "cd " + repo + " && " + cmd + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(full.c_str()), 0) << full;
}

TEST(CodeIdentity, DirtyTreesWithDifferentSourcesDiffer) {
  TempDir tmp;
  const std::string repo = tmp.File("repo");
  tmp.Write("repo/lib/a.cpp", "int a() { return 1; }\n");
  tmp.Write("repo/README.md", "docs\n");
  Sh(repo, "git init -q && git add -A && git -c user.name=t -c user.email=t@t commit -qm one");
  const std::string clean = Identity(tmp, repo);
  EXPECT_EQ(clean.find("dirty"), std::string::npos) << clean;
  EXPECT_EQ(clean.size(), 12u) << clean;  // the abbreviated revision

  tmp.Write("repo/lib/a.cpp", "int a() { return 2; }\n");
  const std::string dirty2 = Identity(tmp, repo);
  tmp.Write("repo/lib/a.cpp", "int a() { return 3; }\n");
  const std::string dirty3 = Identity(tmp, repo);
  EXPECT_EQ(dirty2.rfind(clean + "-dirty+src.", 0), 0u) << dirty2;
  EXPECT_NE(dirty2, dirty3);
  tmp.Write("repo/lib/a.cpp", "int a() { return 2; }\n");
  EXPECT_EQ(Identity(tmp, repo), dirty2);  // the same contents, the same identity

  // An untracked source counts too; a change outside the sources does not.
  tmp.Write("repo/lib/a.cpp", "int a() { return 1; }\n");
  EXPECT_EQ(Identity(tmp, repo), clean);
  tmp.Write("repo/README.md", "other docs\n");
  EXPECT_EQ(Identity(tmp, repo).rfind(clean + "-dirty", 0), 0u);  // git's own -dirty
  Sh(repo, "git checkout -q README.md");
  tmp.Write("repo/lib/new.cpp", "int b();\n");
  EXPECT_EQ(Identity(tmp, repo).rfind(clean + "-dirty+src.", 0), 0u);
}

}  // namespace
}  // namespace imaginav
