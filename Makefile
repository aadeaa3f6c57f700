# imaginav: the entry point. Every target installs what is missing and builds first.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE_FLAGS ?=
BENCH_MODULES = sensing imagination navigation

.PHONY: all deps configure build test test-asan test-slurm fuzz tidy bench experiment run experiments reference reference-variants help compare models paper-models memory-models calibrate eval docs worlds python test-python ros test-ros format format-check clean experiment-slurm experiment-parallel

all: build

deps:
	@./scripts/deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in build-asan/, at -O1 with
# line tables only (-g1: the sanitizers' reports keep file and line; the build takes far less
# than at -O2 -g) and without the benchmarks.
# ASAN_OPTIONS keep leak checking on; third-party leaks at exit are listed in the suppressions.
ASAN_BUILD = build-asan
test-asan: deps
	@test -f $(ASAN_BUILD)/CMakeCache.txt || cmake -S . -B $(ASAN_BUILD) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
	  -DIMAGINAV_SANITIZE=ON -DIMAGINAV_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(ASAN_BUILD) -j$(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) $(ASAN_CTEST_FLAGS)

# libFuzzer targets (clang, ASan + UBSan) in build-fuzz/: the map and catalog loader, the
# experiment file loader, the dataset reader, the model metadata reader, imaginav-compare's
# readers, the map_server and Flatland importers and the episode record reader (imaginav-replay),
# each for FUZZ_RUNS
# executions or FUZZ_SECONDS, whichever comes first, each input limited to 10 s and 2 GB
# (scripts/fuzz.sh; FUZZ_TARGETS picks some, e.g. FUZZ_TARGETS=map).
FUZZ_BUILD = build-fuzz
FUZZ_RUNS ?= 1000000
FUZZ_SECONDS ?= 600
fuzz: deps
	@test -f $(FUZZ_BUILD)/CMakeCache.txt || CXX=clang++ cmake -S . -B $(FUZZ_BUILD) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIMAGINAV_FUZZ=ON
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_map fuzz_experiment fuzz_dataset \
	  fuzz_model_info fuzz_compare fuzz_map_server fuzz_flatland fuzz_record imaginav-dataset \
	  imaginav-render imaginav-export imaginav-navigate
	ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_RUNS) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: build
	@mkdir -p results/bench
	@for m in $(BENCH_MODULES); do \
	  echo "== bench_$$m"; \
	  $(BUILD)/bin/bench_$$m --benchmark_out=results/bench/$$m.json.tmp --benchmark_out_format=json \
	    && mv results/bench/$$m.json.tmp results/bench/$$m.json || exit 1; \
	done

BIN = $(BUILD)/bin
# experiments/NAME.yaml into results/NAME, `--jobs $(JOBS)`: $(call run_experiment,NAME).
run_experiment = $(BIN)/imaginav-experiment -e experiments/$(1).yaml --out results/$(1) --jobs $(JOBS)
# Several in turn, stopping at the first that fails: $(call run_experiments,A B C).
run_experiments = for e in $(1); do $(call run_experiment,$$e) || exit 1; done
TRAIN_MAPS = $(wildcard maps/train/*.yaml)
TEST_MAPS = $(wildcard maps/test/*.yaml)
TRAIN_THREADS ?= 1
# The paper's four models (docs/training.md). One dataset of 30,000 samples from the five original
# training maps and the 100 generated ones, half of its poses from the hard cases. Validation is
# by map: the 60 models validate and calibrate on train0080-0089, the 100 models on
# train0090-0099, and no model trains on either set. The 60 models train from scratch; the 100
# models start from them with a schedule of their own. bf16 mixed precision where the CPU has
# bf16 units (--precision auto), fp32 elsewhere. The two models of each size train side by side,
# one thread each: measured here, 1.6x the throughput of one model on two threads.
# A kill resumes: every run continues from its checkpoint (models/NAME.ckpt), which is removed
# only when all four models are written. `make models` runs this, then `make memory-models`.
GEN_TRAIN_MAPS = $(wildcard maps/generated/train/train*.yaml)
VAL60_MAPS = train0080,train0081,train0082,train0083,train0084,train0085,train0086,train0087,train0088,train0089
VAL100_MAPS = train0090,train0091,train0092,train0093,train0094,train0095,train0096,train0097,train0098,train0099
MODEL_SAMPLES ?= 30000
EPOCHS60 ?= 4
EPOCHS100 ?= 3
SAMPLES100 ?= 8000
TRAIN = $(BIN)/imaginav-train --data data/train --threads $(TRAIN_THREADS) --precision auto --resume \
  --keep-checkpoint
TRAIN60 = $(TRAIN) --size 60 --epochs $(EPOCHS60) --lr 1e-3 --val-maps $(VAL60_MAPS) \
  --exclude-maps $(VAL100_MAPS) --max-val-samples 1500
TRAIN100 = $(TRAIN) --size 100 --epochs $(EPOCHS100) --lr 5e-4 --max-samples $(SAMPLES100) \
  --val-maps $(VAL100_MAPS) --exclude-maps $(VAL60_MAPS) --max-val-samples 1000
paper-models: build
	@echo "== make paper-models 1/3: the dataset (data/train, $(MODEL_SAMPLES) samples)"
	$(BIN)/imaginav-dataset --maps $(TRAIN_MAPS) $(GEN_TRAIN_MAPS) \
	  --out data/train --samples $(MODEL_SAMPLES) --seed 1 --jobs $(JOBS) \
	  --hard-share 0.5 --long-table-weight 3 --rotated-weight 2
	@echo "== make paper-models 2/3: unet60 and unet60ext side by side ($(EPOCHS60) epochs)"
	$(TRAIN60) --truth normal --out models/unet60.pt --seed 1 & pid=$$!; \
	$(TRAIN60) --truth ext --out models/unet60ext.pt --seed 2; st=$$?; wait $$pid && test $$st -eq 0
	@echo "== make paper-models 3/3: unet100 and unet100ext side by side ($(EPOCHS100) epochs)"
	$(TRAIN100) --truth normal --out models/unet100.pt --init models/unet60.pt --seed 3 & pid=$$!; \
	$(TRAIN100) --truth ext --out models/unet100ext.pt --init models/unet60ext.pt --seed 4; \
	  st=$$?; wait $$pid && test $$st -eq 0
	rm -f models/unet60.ckpt models/unet60ext.ckpt models/unet100.ckpt models/unet100ext.ckpt

# The observation variants beside the paper's four (docs/agents.md): one dataset with history
# (data/history: every sample the end of a collision-free approach, with the semantic memory of
# its last MEMORY_S seconds and the 100 x 100 scan), then five models, each fine-tuned from the
# paper model of its window size and truth, with that model's validation and excluded maps:
#   mem60ext    memory 60 x 60 -> 60 x 60          (from unet60ext)
#   wide60ext   memory 100 x 100 -> the central 60 x 60 (from unet100ext)
#   wide60      the same, normal truth             (from unet100)
#   mem100ext   memory 100 x 100 -> 100 x 100      (from unet100ext)
#   scan100ext  the current scan 100 x 100 -> 100 x 100 (from unet100ext): the wider view alone
# The first three side by side, then the last two, one thread each, resumable like
# `make paper-models`. Needs models/unet60ext.pt, models/unet100.pt and models/unet100ext.pt.
MEMORY_S ?= 4
HISTORY_SAMPLES ?= 30000
EPOCHS_MEM60 ?= 2
EPOCHS_MEM100 ?= 1
SAMPLES_MEM60 ?= 12000
SAMPLES_MEM100 ?= 8000
HISTORY_DATA = $(BIN)/imaginav-dataset --maps $(TRAIN_MAPS) $(GEN_TRAIN_MAPS) \
  --out data/history --samples $(HISTORY_SAMPLES) --seed 5 --jobs $(JOBS) \
  --hard-share 0.5 --long-table-weight 3 --rotated-weight 2 --memory-s $(MEMORY_S)
HTRAIN_ANY = $(BIN)/imaginav-train --data data/history --threads $(TRAIN_THREADS) --precision auto \
  --resume
HTRAIN = $(HTRAIN_ANY) --truth ext
HTRAIN60 = $(HTRAIN) --epochs $(EPOCHS_MEM60) --lr 3e-4 --max-samples $(SAMPLES_MEM60) --val-maps $(VAL60_MAPS) \
  --exclude-maps $(VAL100_MAPS) --max-val-samples 1500 --init models/unet60ext.pt
# The schedule and maps of every 100 x 100 network (wide60ext, wide60, mem100ext, scan100ext).
SCHEDULE100 = --epochs $(EPOCHS_MEM100) --lr 2e-4 --max-samples $(SAMPLES_MEM100) --val-maps $(VAL100_MAPS) \
  --exclude-maps $(VAL60_MAPS) --max-val-samples 1000
HTRAIN100 = $(HTRAIN) $(SCHEDULE100) --init models/unet100ext.pt
# The memory over 100 x 100, imagining its central 60 x 60 (wide60ext, wide60).
WIDE60 = --size 60 --observation memory --observation-size 100 --memory-s $(MEMORY_S)
MEMORY_MODELS = mem60ext wide60ext wide60 mem100ext scan100ext
memory-models: build
	@echo "== make memory-models 1/3: the dataset with history (data/history, $(HISTORY_SAMPLES) samples)"
	$(HISTORY_DATA)
	@echo "== make memory-models 2/3: mem60ext, wide60ext and wide60 side by side"
	$(HTRAIN60) --size 60 --observation memory --observation-size 60 --memory-s $(MEMORY_S) \
	  --out models/mem60ext.pt --seed 11 & p1=$$!; \
	$(HTRAIN_ANY) --truth normal $(SCHEDULE100) --init models/unet100.pt $(WIDE60) \
	  --out models/wide60.pt --seed 12 & p2=$$!; \
	$(HTRAIN100) $(WIDE60) --out models/wide60ext.pt --seed 12; st=$$?; \
	  wait $$p1; s1=$$?; wait $$p2; s2=$$?; test $$st -eq 0 -a $$s1 -eq 0 -a $$s2 -eq 0
	@echo "== make memory-models 3/3: mem100ext and scan100ext side by side"
	$(HTRAIN100) --size 100 --observation memory --observation-size 100 --memory-s $(MEMORY_S) \
	  --out models/mem100ext.pt --seed 13 & pid=$$!; \
	$(HTRAIN100) --size 100 --observation scan --observation-size 100 \
	  --out models/scan100ext.pt --seed 14; st=$$?; wait $$pid && test $$st -eq 0
	rm -f $(addprefix models/,$(addsuffix .ckpt,$(MEMORY_MODELS)))

# Every shipped model in one resumable run: the paper's four, then the five variants.
models: build
	$(MAKE) paper-models
	$(MAKE) memory-models

# Recalibrates every shipped model on its own validation maps with the calibration search of
# imaginav-train (--calibrate-only: the same validation samples as the training run, the weights
# untouched), and records in a model file that predates it the observation its metadata
# declares. Needs data/train and data/history (the first step of `make paper-models` and of
# `make memory-models`).
CALIBRATE = $(BIN)/imaginav-train --threads 2 --precision auto --calibrate-only
calibrate: build
	@for m in unet60:normal unet60ext:ext; do \
	  $(CALIBRATE) --data data/train --size 60 --truth $${m#*:} --out models/$${m%%:*}.pt --max-val-samples 1500 \
	    --exclude-maps $(VAL100_MAPS) || exit 1; done
	@for m in unet100:normal unet100ext:ext; do \
	  $(CALIBRATE) --data data/train --size 100 --truth $${m#*:} --out models/$${m%%:*}.pt --max-val-samples 1000 \
	    --exclude-maps $(VAL60_MAPS) || exit 1; done
	$(CALIBRATE) --data data/history --size 60 --truth ext --out models/mem60ext.pt --max-val-samples 1500 \
	  --exclude-maps $(VAL100_MAPS)
	@for m in wide60ext:60:ext wide60:60:normal mem100ext:100:ext scan100ext:100:ext; do \
	  set -- $$(echo $$m | tr : ' '); \
	  $(CALIBRATE) --data data/history --size $$2 --truth $$3 --out models/$$1.pt --max-val-samples 1000 \
	    --exclude-maps $(VAL60_MAPS) || exit 1; done

# The result tables of README.md and docs/agents.md, from results/reference (scripts/docs.py);
# the test suite checks that the committed text is what the files give.
docs:
	/usr/bin/python3 scripts/docs.py --bin $(BIN)

# The generated map sets (maps/README.md): fixed seeds, byte-identical on every run.
worlds: build
	$(BIN)/imaginav-generate --count 100 --seed 1001 --role train --prefix train --out maps/generated/train --force
	$(BIN)/imaginav-generate --count 10 --seed 2002 --role dev --prefix dev --out maps/dev --force
	$(BIN)/imaginav-generate --count 20 --seed 3003 --role heldout --prefix heldout --out maps/heldout --force
	$(BIN)/imaginav-generate --count 20 --seed 4004 --role heldout --prefix heldout2_ --room-max 20 \
	  --max-table-length 8 --out maps/heldout2 --force
	$(BIN)/imaginav-generate --count 20 --seed 5005 --role heldout --prefix heldout3_ --room-max 20 \
	  --max-table-length 8 --out maps/heldout3 --force

# Any experiment by name: `make run EXP=heldout2` runs experiments/heldout2.yaml into
# results/heldout2 (a rerun resumes where a killed one stopped); EXP="a b c" runs several in
# turn, stopping at the first that fails. `make reference EXP=NAME` refreshes
# results/reference/NAME from that run (scripts/reference.sh); without EXP it refreshes paper and
# quick. `make experiments` lists the experiment files.
run: build
	@test -n "$(EXP)" || { echo "usage: make run EXP=NAME (experiments/NAME.yaml; make experiments lists them)" >&2; exit 2; }
	@for e in $(EXP); do test -f experiments/$$e.yaml || { echo "run: no experiments/$$e.yaml (make experiments lists them)" >&2; exit 2; }; done
	$(call run_experiments,$(EXP))

experiments:
	@for f in experiments/*.yaml; do n=$$(basename $$f .yaml); \
	  printf '%-22s %s\n' $$n "$$(sed -n '1s/^# *//p' $$f)"; done

# Table II and beyond from the shipped models: results/imagination/table_imagination.csv (the
# networks in fp32 on every CPU, as the committed table was made).
eval: build
	$(BIN)/imaginav-eval --models models/unet60.pt models/unet60ext.pt models/unet100.pt \
	  models/unet100ext.pt --maps $(TEST_MAPS) --samples 200 --seed 7 --precision fp32 \
	  --out results/imagination

# The paper's experiment with the shipped models: results/paper/ (resumes where a killed run
# stopped); `make run EXP=quick` is one map, two paths, two agents. `make compare A=DIR B=DIR`.
EXPERIMENT_JOBS ?= $(JOBS)
experiment: build
	$(BIN)/imaginav-experiment -e experiments/paper.yaml --out results/paper --jobs $(EXPERIMENT_JOBS)

# What each target does.
help:
	@echo "build, test         build everything; the test suite (test-asan: under the sanitizers; fuzz)"
	@echo "experiment          the paper's experiment into results/paper (about 13 min on 2 cores)"
	@echo "run EXP=NAME        experiments/NAME.yaml into results/NAME (EXP=\"a b\": several in turn)"
	@echo "experiments         the experiment files, each with its first line"
	@echo "reference [EXP=..]  refresh results/reference/NAME from a fresh run (default: paper quick)"
	@echo "reference-variants  refresh every reference in which an observation variant drives"
	@echo "compare A=.. B=..   compare two result folders (exit 3 when they differ)"
	@echo "eval                Table II and beyond into results/imagination"
	@echo "models              retrain every shipped model (paper-models, memory-models, calibrate)"
	@echo "worlds, docs        regenerate the map sets; the generated blocks of README.md and docs/"
	@echo "experiment-slurm, experiment-parallel   an experiment in shards (EXP=FILE SHARDS=N)"
	@echo "ros, test-ros, python, test-python, test-slurm   the optional parts and their tests"
	@echo "bench, tidy, format, format-check, clean"

# Sharded on a cluster: `make experiment-slurm EXP=experiments/paper.yaml SHARDS=8
# [PARTITION=p] [OUT=dir]` submits an array of SHARDS shards and a report job that runs after all
# of them succeeded, and prints the job ids. OUT (default results/<name>) must be on a folder
# every node shares, and every node runs this build. Without Slurm: `make experiment-parallel`
# (GNU parallel, optionally HOSTS=sshloginfile). See the README.
SHARDS ?= 4
EXP_OUT = $(or $(OUT),results/$(basename $(notdir $(EXP))))
experiment-slurm: build
	@test -n "$(EXP)" || { echo "usage: make experiment-slurm EXP=FILE SHARDS=N [PARTITION=P] [OUT=DIR]" >&2; exit 2; }
	scripts/slurm/submit.sh $(EXP) $(EXP_OUT) $(SHARDS) "$(PARTITION)" $(BIN)

experiment-parallel: build
	@test -n "$(EXP)" || { echo "usage: make experiment-parallel EXP=FILE SHARDS=N [HOSTS=FILE] [OUT=DIR]" >&2; exit 2; }
	scripts/parallel/experiment.sh $(EXP) $(EXP_OUT) $(SHARDS) $(JOBS) "$(HOSTS)" $(BIN)

# The sharded runner on a real single-node Slurm started on this machine (root; stops it after).
test-slurm: build
	tests/slurm/slurm_test.sh $(BIN)

# PyTorch interchange (optional; docs/pytorch.md): installs Debian's python3-torch, numpy, opencv
# and yaml for /usr/bin/python3 (scripts/deps.sh --python), then builds the tools it uses.
python: deps
	@./scripts/deps.sh --python
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DIMAGINAV_PYTHON=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS) --target imaginav-model imaginav-dataset imaginav-train \
	  imaginav-navigate imaginav-experiment

# Export of every shipped model against the C++ network, the import round trip, tampered state
# dicts, python/train.py into an experiment, the npz export, and docs/pytorch.md as written.
test-python: python
	cd $(BUILD) && ctest --output-on-failure -L python -j$(JOBS)

# ROS 1 (optional; docs/ros.md): installs Debian's ROS packages (scripts/deps.sh --ros lists
# them), then builds the node, the simulation bridge and the tools their tests use, in $(BUILD).
# The core build and `make test` need none of it.
ros: deps
	@./scripts/deps.sh --ros
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DIMAGINAV_ROS=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS) --target imaginav-ros-imagination imaginav-ros-sim \
	  imaginav-navigate imaginav-imagine

# The ROS tests against a real master: the bag, the node's parameters, a bag replayed into the
# node against imaginav-imagine, the latency, and docs/ros.md's commands as written.
test-ros: ros
	cd $(BUILD) && ctest --output-on-failure -L ros

compare: build
	@test -n "$(A)" -a -n "$(B)" || { echo "usage: make compare A=DIR B=DIR [TOL=FILE]" >&2; exit 2; }
	$(BIN)/imaginav-compare $(A) $(B) $(if $(TOL),--tol $(TOL))

# Refreshes committed references from fresh runs (after a change of behaviour): EXP's, or paper's
# and quick's.
REFERENCE_EXP = $(or $(EXP),paper quick)
reference: build
	$(call run_experiments,$(REFERENCE_EXP))
	@mkdir -p results/reference
	@for e in $(REFERENCE_EXP); do scripts/reference.sh $$e || exit 1; done

# Every reference in which an observation variant (`make memory-models`) drives, refreshed after
# those models change: about 3,300 episodes, some 3 h on 2 cores.
VARIANT_REFERENCES = dev-observation dev-drift dev-postprocess dev-goal dev-reverse dev-wide60 \
  dev-wide60-threshold test-observation heldout-observation test-goal heldout-goal heldout2-goal \
  test-erode heldout-erode heldout2-erode test-wide60 heldout-wide60 heldout2-wide60 heldout2
reference-variants:
	$(MAKE) reference EXP="$(VARIANT_REFERENCES)"

# clang-tidy (.clang-tidy: bugprone, performance, a few modernize checks) over the project's
# library and tool sources, from build/compile_commands.json; any finding fails. The headers the
# sources include are checked through them. Compiler warnings are errors here whatever the build's
# flags, so a local run finds what CI's -Werror build finds. Only the findings are printed.
TIDY_FILES = $(shell git ls-files 'lib/*.cpp' 'bin/*.cpp')
tidy: configure
	@run-clang-tidy -quiet -p $(BUILD) -j $(JOBS) -extra-arg=-Werror \
	  $(addprefix $(CURDIR)/,$(TIDY_FILES)) \
	  > $(BUILD)/tidy.log 2>&1; status=$$?; \
	  sed 's/\x1b\[[0-9;]*m//g' $(BUILD)/tidy.log | grep -E -A3 '(warning|error): ' \
	    | grep -v -E 'warnings( and [0-9]+ errors?)? generated'; \
	  if [ $$status -ne 0 ]; then echo "tidy: findings, see $(BUILD)/tidy.log"; exit 1; fi; \
	  echo "tidy: $(words $(TIDY_FILES)) files clean"

FORMAT_FILES = $(shell git ls-files '*.cpp' '*.h')
format-check: deps
	clang-format --dry-run --Werror $(FORMAT_FILES)

format: deps
	clang-format -i $(FORMAT_FILES)

clean:
	rm -rf $(BUILD)
