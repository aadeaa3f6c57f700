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

int main(int argc, char** argv) {
  CLI::App app(
      "Evaluates imagination models and baselines on seeded poses from the test maps;\n"
      "writes table_imagination.csv and examples.png.",
      "imaginav-eval");
  app.footer(
      "Example: imaginav-eval --models models/unet60.pt models/unet60ext.pt --maps "
      "maps/test/*.yaml --samples 200 --seed 7 --out results/imagination");
  std::vector<std::string> models, map_paths;
  std::string out_dir;
  int samples = 200, examples = 4, max_radius = 12;
  unsigned long long seed = 7;
  int threads = 1;
  app.add_option("--models", models,
                 "the models: files path/NAME.pt, model names, or agent presets that run a model "
                 "(agents/NAME.yaml beside the models folder: ./models if it exists, else the "
                 "repository's; columns named by the preset, its imagination options applied)")
      ->required();
  app.add_option("--maps", map_paths, "evaluation maps")->required();
  app.add_option("--samples", samples, "poses per map");
  app.add_option("--seed", seed, "seed of the evaluation set");
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--examples", examples, "example rows in examples.png");
  bool choose_dilate = false;
  app.add_flag("--choose-dilate", choose_dilate,
               "the `dilate` columns at their best radius on these maps (up to --max-radius) "
               "instead of the radii chosen on the dev maps (7, 10, 24, 25 px); for the dev maps "
               "only, never the maps you report");
  app.add_option("--max-radius", max_radius,
                 "largest dilation radius tried with --choose-dilate [px of 0.05 m]");
  app.add_option("--threads", threads, "intra-op threads");
  std::string precision = "auto";
  double mask_sigma = NAN;
  int mask_kernel = 0;
  std::vector<std::string> postprocess = {"calibrated", "paper"};
  app.add_option("--postprocess", postprocess,
                 "the post-processings to report for every model, each a column: calibrated "
                 "(the model's mask and threshold; column NAME), paper (sigma 5 px, 31 x 31, "
                 "threshold 0.2; column NAME+postprocess_paper), none (no mask, threshold 0.5; "
                 "NAME+postprocess_none)")
      ->delimiter(',');
  app.add_option("--mask-sigma", mask_sigma,
                 "every model's mask sigma [px], overriding the post-processing's")
      ->default_str("--postprocess's");
  app.add_option("--mask-kernel", mask_kernel,
                 "every model's mask kernel [px, odd], overriding the post-processing's")
      ->default_str("--postprocess's");
  app.add_option("--precision", precision,
                 "inference arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)");

  return RunTool(app, argc, argv, [&] {
    RequireIntRange("command line", "--samples", samples, 1, 100000);
    RequireIntRange("command line", "--examples", examples, 0, 100);
    RequireIntRange("command line", "--max-radius", max_radius, 1, 50);
    CheckOutputDir(out_dir);
    std::vector<world::Map> maps;
    maps.reserve(map_paths.size());
    for (const auto& p : map_paths) maps.push_back(tools::LoadMap(p));
    ImaginerOptions io;
    io.threads = threads;
    io.precision = ParsePrecision(precision, "--precision");
    io.mask_sigma = mask_sigma;
    io.mask_kernel = mask_kernel;
    // Each model as named: a file, a model name or a preset (its own imagination options).
    std::vector<tools::NamedModel> named;
    std::vector<ImaginerOptions> options;
    named.reserve(models.size());
    options.reserve(models.size());
    for (const auto& m : models) {
      imagination::AgentOptions ao;
      ao.imaginer = io;
      std::string pp = "calibrated", prec = precision;
      named.push_back(tools::ResolveModel(
          m, tools::ModelsDir(""), ao, pp, prec,
          [&](const std::string& field) {
            return (field == "imaginer.mask_sigma" && app.count("--mask-sigma")) ||
                   (field == "imaginer.mask_kernel" && app.count("--mask-kernel")) ||
                   (field == "imaginer.threads" && app.count("--threads")) ||
                   field == "precision" || field == "postprocess";  // one for every column
          },
          "--models"));
      options.push_back(ao.imaginer);
    }
    for (size_t i = 0; i < named.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (named[i].label == named[j].label)
          throw ValidationError(
              "command line", "--models", models[i],
              "names the model " + named[i].label + " twice: its columns would repeat");
    std::vector<PostProcessing> pps;
    for (const auto& p : postprocess) {
      const PostProcessing pp = ParsePostProcessing(p, "--postprocess");
      if (std::find(pps.begin(), pps.end(), pp) != pps.end())
        throw ValidationError("command line", "--postprocess", p, "is listed twice");
      pps.push_back(pp);
    }
    if (pps.empty())
      throw ValidationError("command line", "--postprocess", "", "names no post-processing");
    // One Imaginer per model and post-processing, the model's post-processings side by side
    // (the evaluation runs each network once per pose for all of them).
    std::vector<Imaginer> imaginers;
    imaginers.reserve(models.size() * pps.size());
    EvaluationOptions eo;
    for (size_t i = 0; i < named.size(); ++i) {
      const ModelFiles files = ModelFiles::Read(named[i].file);
      ImaginerOptions mo = options[i];
      for (const PostProcessing pp : pps) {
        mo.postprocess = pp;
        imaginers.emplace_back(files, mo);
        // A model under its own name keeps the model's (""); a preset's columns take its name.
        eo.names.push_back(named[i].label == imaginers.back().info().name ? "" : named[i].label);
      }
    }
    std::fprintf(stderr, "imaginav-eval: inference in %s\n", PrecisionName(io.precision));

    std::vector<const world::Map*> map_ptrs;
    map_ptrs.reserve(maps.size());
    for (const auto& m : maps) map_ptrs.push_back(&m);
    std::vector<const Imaginer*> model_ptrs;
    model_ptrs.reserve(imaginers.size());
    for (const auto& m : imaginers) model_ptrs.push_back(&m);
    eo.samples = samples;
    eo.seed = seed;
    eo.examples = examples;
    eo.max_radius = max_radius;
    eo.choose_dilate = choose_dilate;
    // The paper's Table II beside ours only on its three test maps together (its counts are
    // sums over the three).
    std::vector<std::pair<std::string, std::string>> set;
    set.reserve(maps.size());
    for (const auto& m : maps) set.emplace_back(m.name(), m.role());
    eo.paper_columns = paper::IsPaperTestSet(set);
    eo.Validate();
    Progress progress("imaginav-eval", static_cast<long long>(samples) * maps.size());
    const Evaluation ev = Evaluate(map_ptrs, model_ptrs, eo, &progress);
    OutputSet out(out_dir);
    out.Add("table_imagination.csv", ev.table_csv);
    if (!ev.examples.empty()) out.Add("examples.png", EncodePng(ev.examples));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
    out.RemoveOtherOutputs({"examples.png"});
    std::fprintf(stderr, "imaginav-eval: wrote %s/table_imagination.csv\n", out_dir.c_str());
  });
}
