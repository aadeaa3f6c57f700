// The shipped models' metadata: complete enough to reproduce each model, and made by a commit of
// this repository (never an uncommitted tree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "imagination/model_info.h"
#include "test_util.h"

using namespace imaginav;
using namespace imaginav::imagination;

namespace {

bool Disjoint(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return std::none_of(a.begin(), a.end(), [&](const std::string& m) {
    return std::find(b.begin(), b.end(), m) != b.end();
  });
}

std::string SourcePathOf(const std::string& p) { return imaginav::testing::SourcePath(p); }

ModelInfo Shipped(const std::string& name) {
  return ModelInfo::Load(imaginav::testing::SourcePath("models/" + name + ".yaml"));
}

}  // namespace

TEST(ShippedModels, MetadataIsCompleteAndNamesACommit) {
  // The paper's four and the observation variants; any other model in models/ too.
  std::vector<std::string> names = {"unet60",     "unet60ext",  "unet100",
                                    "unet100ext", "mem60ext",   "wide60ext",
                                    "mem100ext",  "scan100ext", "wide60"};
  for (const auto& entry : std::filesystem::directory_iterator(SourcePathOf("models")))
    if (entry.path().extension() == ".pt" &&
        std::find(names.begin(), names.end(), entry.path().stem().string()) == names.end())
      names.push_back(entry.path().stem().string());
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const ModelInfo m = Shipped(name);
    EXPECT_EQ(m.name, name);
    EXPECT_TRUE(std::regex_match(m.revision, std::regex("[0-9a-f]{12}"))) << m.revision;
    // The revision is a commit of this repository (CI runs on a full clone).
    const std::string git = "git -C " + imaginav::testing::SourcePath("") + " cat-file -e " +
                            m.revision + "^{commit} 2>/dev/null";
    EXPECT_EQ(std::system(git.c_str()), 0) << m.revision << " is not a commit here";
    // The calibration names a commit too: the training run's, or a later `make calibrate`.
    const std::string cal = "git -C " + imaginav::testing::SourcePath("") + " cat-file -e " +
                            m.calibration.revision + "^{commit} 2>/dev/null";
    EXPECT_TRUE(std::regex_match(m.calibration.revision, std::regex("[0-9a-f]{12}")))
        << m.calibration.revision;
    EXPECT_EQ(std::system(cal.c_str()), 0) << m.calibration.revision << " is not a commit here";
    EXPECT_FALSE(m.dataset.empty());
    EXPECT_TRUE(std::regex_match(m.dataset_hash, std::regex("[0-9a-f]{16}"))) << m.dataset_hash;
    EXPECT_GT(m.samples, 0);
    EXPECT_GT(m.seed, 0u);
    EXPECT_FALSE(m.maps.empty());
    EXPECT_GT(m.epochs, 0);
    EXPECT_GT(m.train_seconds, 0);
    const auto& t = m.training;
    EXPECT_FALSE(t.maps.empty());
    EXPECT_GT(t.samples, 0);
    EXPECT_LE(t.samples, m.samples);
    EXPECT_GT(t.batch, 0);
    EXPECT_GT(t.lr, 0);
    EXPECT_GE(t.lr_min, 0);
    EXPECT_EQ(t.schedule, "cosine");
    EXPECT_GT(t.seed, 0u);
    EXPECT_TRUE(t.precision == "fp32" || t.precision == "bf16") << t.precision;
    EXPECT_GT(t.threads, 0);
    EXPECT_FALSE(t.augmentation.empty());
    // Validation by map: its maps are the dataset's, and none of them trained.
    EXPECT_FALSE(m.val_maps.empty());
    EXPECT_GT(m.val_samples, 0);
    EXPECT_TRUE(Disjoint(t.maps, m.val_maps));
    for (const auto& v : m.val_maps)
      EXPECT_NE(std::find(m.maps.begin(), m.maps.end(), v), m.maps.end()) << v;
    EXPECT_FALSE(m.calibration.sigmas.empty());
    EXPECT_FALSE(m.calibration.thresholds.empty());
    EXPECT_GT(m.val_iou_post, 0);
    EXPECT_GT(m.calibration.paper_iou, 0);
    // Nothing its initial weights, or theirs, trained on picked its threshold and mask. (A
    // parent's validation maps only picked the parent's threshold: no weight was fit on them.)
    for (std::string init = m.init; !init.empty();) {
      const std::string stem = std::filesystem::path(init).stem().string();
      const ModelInfo parent = Shipped(stem);
      EXPECT_TRUE(Disjoint(parent.training.maps, m.val_maps)) << stem;
      init = parent.init;
    }
    // What it sees and imagines is recorded, and the network's window holds both.
    EXPECT_EQ(m.size, std::max(m.observation.size, m.OutputSize()));
  }
}
