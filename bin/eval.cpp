// imaginav-eval: Table II of the paper and more, on a seeded evaluation set from the test maps:
// per model the imagination pixels, in-object and out-of-object pixels, the in-object share,
// and IoU / precision / recall / F1 against its own and the normal ground truth; the same for
// the baselines `dilate` (best radius) and `none` (hits only).
#include <algorithm>
#include <cmath>

#include "bin/common.h"
#include "core/io.h"
#include "core/paper.h"
#include "imagination/evaluation.h"

using namespace imaginav;
using namespace imaginav::imagination;

namespace {

struct Args {
  std::vector<std::string> models, map_paths;
  std::string out_dir, precision = "auto";
  EvaluationOptions eo;
  int threads = 1, mask_kernel = 0;
  double mask_sigma = NAN;
  std::vector<std::string> postprocess = {"calibrated", "paper"};
};

void AddFlags(CLI::App& app, Args& a) {
  app.add_option("--models", a.models,
                 "the models: files path/NAME.pt, model names, or agent presets that run a model "
                 "(agents/NAME.yaml beside the models folder: ./models if it exists, else the "
                 "repository's; columns named by the preset, its imagination options applied)")
      ->required();
  app.add_option("--maps", a.map_paths, "evaluation maps")->required();
  app.add_option("--seed", a.eo.seed, "seed of the evaluation set");
  app.add_option("--out", a.out_dir, "output folder")->required();
  app.add_flag("--choose-dilate", a.eo.choose_dilate,
               "the `dilate` columns at their best radius on these maps (up to --max-radius) "
               "instead of the radii chosen on the dev maps (7, 10, 24, 25 px); for the dev maps "
               "only, never the maps you report");
  app.add_option("--threads", a.threads, "intra-op threads");
  app.add_option("--postprocess", a.postprocess,
                 "the post-processings to report for every model, each a column: calibrated "
                 "(the model's mask and threshold; column NAME), paper (sigma 5 px, 31 x 31, "
                 "threshold 0.2; column NAME+postprocess_paper), none (no mask, threshold 0.5; "
                 "NAME+postprocess_none)")
      ->delimiter(',');
  app.add_option("--mask-sigma", a.mask_sigma,
                 "every model's mask sigma [px], overriding the post-processing's")
      ->default_str("--postprocess's");
  app.add_option("--mask-kernel", a.mask_kernel,
                 "every model's mask kernel [px, odd], overriding the post-processing's")
      ->default_str("--postprocess's");
  app.add_option("--precision", a.precision,
                 "inference arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)");
  // The evaluation's options from their declarations (docs/options.md).
  tools::AddFieldFlags(app, tools::FieldsOf(a.eo, ""), "Evaluation options");
  tools::AddOptionsTableFlag(
      app, [&a] { return tools::FieldsOf(a.eo, ""); }, "the evaluation's options");
}

// Each model as named: a file, a model name or a preset (with its own imagination options).
std::vector<std::pair<tools::NamedModel, ImaginerOptions>> NamedModels(const Args& a,
                                                                       const CLI::App& app) {
  ImaginerOptions io;
  io.threads = a.threads;
  io.precision = ParsePrecision(a.precision, "--precision");
  io.mask_sigma = a.mask_sigma;
  io.mask_kernel = a.mask_kernel;
  std::vector<std::pair<tools::NamedModel, ImaginerOptions>> named;
  for (const auto& m : a.models) {
    imagination::AgentOptions ao;
    ao.imaginer = io;
    const tools::NamedModel model = tools::ResolveModel(
        m, tools::ModelsDir(""), ao,
        [&](const std::string& field) {
          return (field == "imaginer.mask_sigma" && app.count("--mask-sigma")) ||
                 (field == "imaginer.mask_kernel" && app.count("--mask-kernel")) ||
                 (field == "imaginer.threads" && app.count("--threads")) || field == "precision" ||
                 field == "postprocess";  // one for every column
        },
        "--models");
    for (const auto& [earlier, options] : named)
      if (earlier.label == model.label)
        throw ValidationError(
            "command line", "--models", m,
            "names the model " + model.label + " twice: its columns would repeat");
    named.emplace_back(model, ao.imaginer);
  }
  return named;
}

std::vector<PostProcessing> PostProcessings(const std::vector<std::string>& names) {
  std::vector<PostProcessing> pps;
  for (const auto& p : names) {
    const PostProcessing pp = ParsePostProcessing(p, "--postprocess");
    if (std::find(pps.begin(), pps.end(), pp) != pps.end())
      throw ValidationError("command line", "--postprocess", p, "is listed twice");
    pps.push_back(pp);
  }
  if (pps.empty())
    throw ValidationError("command line", "--postprocess", "", "names no post-processing");
  return pps;
}

void Run(Args& a, const CLI::App& app) {
  a.eo.Validate();
  CheckOutputDir(a.out_dir);
  std::vector<world::Map> maps;
  maps.reserve(a.map_paths.size());
  for (const auto& p : a.map_paths) maps.push_back(tools::LoadMap(p));
  const auto named = NamedModels(a, app);
  const std::vector<PostProcessing> pps = PostProcessings(a.postprocess);
  // One Imaginer per model and post-processing, the model's post-processings side by side
  // (the evaluation runs each network once per pose for all of them).
  std::vector<Imaginer> imaginers;
  imaginers.reserve(named.size() * pps.size());
  for (const auto& [model, options] : named) {
    const ModelFiles files = ModelFiles::Read(model.file);
    ImaginerOptions mo = options;
    for (const PostProcessing pp : pps) {
      mo.postprocess = pp;
      imaginers.emplace_back(files, mo);
      // A model under its own name keeps the model's (""); a preset's columns take its name.
      a.eo.names.push_back(model.label == imaginers.back().info().name ? "" : model.label);
    }
  }
  std::fprintf(stderr, "imaginav-eval: inference in %s\n",
               PrecisionName(ParsePrecision(a.precision, "--precision")));
  std::vector<const world::Map*> map_ptrs;
  std::vector<std::pair<std::string, std::string>> set;
  map_ptrs.reserve(maps.size());
  set.reserve(maps.size());
  for (const auto& m : maps) {
    map_ptrs.push_back(&m);
    set.emplace_back(m.name(), m.role());
  }
  std::vector<const Imaginer*> model_ptrs;
  model_ptrs.reserve(imaginers.size());
  for (const auto& m : imaginers) model_ptrs.push_back(&m);
  // The paper's Table II beside ours only on its three test maps together (its counts are
  // sums over the three).
  a.eo.paper_columns = paper::IsPaperTestSet(set);
  Progress progress("imaginav-eval", static_cast<long long>(a.eo.samples) * maps.size());
  const Evaluation ev = Evaluate(map_ptrs, model_ptrs, a.eo, &progress);
  OutputSet out(a.out_dir);
  out.Add("table_imagination.csv", ev.table_csv);
  if (!ev.examples.empty()) out.Add("examples.png", EncodePng(ev.examples));
  out.Add("run.yaml", RunMetadataYaml(app));
  out.Commit();
  out.RemoveOtherOutputs({"examples.png"});
  std::fprintf(stderr, "imaginav-eval: wrote %s/table_imagination.csv\n", a.out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Evaluates imagination models and baselines on seeded poses from the test maps;\n"
      "writes table_imagination.csv and examples.png.",
      "imaginav-eval");
  app.footer(
      "Example: imaginav-eval --models models/unet60.pt models/unet60ext.pt --maps "
      "maps/test/*.yaml --samples 200 --seed 7 --out results/imagination");
  Args a;
  AddFlags(app, a);
  return RunTool(app, argc, argv, [&] { Run(a, app); });
}
