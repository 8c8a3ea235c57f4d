# granshear: the study pipeline.  Two commands on a fresh Debian 12 machine:
#   make study    the quick profile end to end (set-up, runs, report)
#   make test     the tests (set-up included)
# Each target makes files from files: rerunning a study runs only the lines whose result
# file is missing, failed or incomplete.
SHELL  := /bin/bash
PYTHON := /usr/bin/python3
PROFILE ?= quick
SCENE   ?= lebc
JOBS    ?= 2
RESULTS ?= results
# the baffled box's studies are the profiles sbc_quick and sbc_paper
STUDY_NAME := $(if $(filter sbc,$(SCENE)),sbc_$(PROFILE),$(PROFILE))
STUDY   := $(RESULTS)/$(STUDY_NAME)
SCRIPT  := yade_scripts/$(SCENE)_shear.py
REPORT  ?= report/$(PROFILE)
DEB_PACKAGES := yade python3-numpy python3-scipy python3-pandas python3-matplotlib python3-pytest
SLURM_PACKAGES := slurm-wlm munge
# python3-lammps: the own-spin torque's reference in LAMMPS's Python (the tests'); liblammps-dev ... g++:
# build/lmp_granshear, LAMMPS with the pair style granshear/lsd (the tangential spring kept, eq. 5 on
# the own spin; yade_scripts/lammps_pair)
LAMMPS_PACKAGES := lammps python3-lammps liblammps-dev libfmt-dev libopenmpi-dev g++
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# BACKEND=slurm submits the study as one SLURM job array (studies/slurm.py); options for a
# real cluster: SLURM_PARTITION, SLURM_ACCOUNT, SLURM_EXTRA (more sbatch options),
# SLURM_PREAMBLE (shell lines before yade, e.g. module load), SLURM_MARGIN (time-limit factor)
BACKEND ?= yade-batch
SLURM_MARGIN ?= 1.5
# TIME_LIMIT=2.5h (or 90m, 5400): `make runs`/`study` and `make error-vs-runtime` stop their runs
# after that much wall time, each at its next sample after a checkpoint; the next make resumes
TIME_LIMIT ?=
LIMIT := $(if $(TIME_LIMIT),--time-limit $(TIME_LIMIT))

.PHONY: setup setup-slurm setup-lammps crosscheck law-comparison test-slurm study runs report test bench bench-lammps cost ft4 params stability error-vs-runtime reproduce reproduce-lammps attribution calibrate calibrate-runs render-check clean

# install the Debian packages of $(1) that are missing (apt-get options $(2)); nothing when all are there
define install_missing
	@missing=$$(for p in $(1); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	    echo "granshear: installing" $$missing; \
	    $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $(2) $$missing; \
	fi
endef

## setup: install the Debian packages that are missing (nothing when all are there)
# --no-install-recommends: 192 packages, 1.44 GB installed, instead of 270 and 1.59 GB (apt-get -s
# against this image's state before set-up); the 78 recommends (numba, tables, openpyxl, bs4, jinja2,
# modemmanager, avahi, wpasupplicant, gstreamer, Qt Wayland, fonts, ...) serve nothing here: the
# scenes, yade-batch and the tests ran with them removed
setup:
	$(call install_missing,$(DEB_PACKAGES),--no-install-recommends)

# slurm-wlm's recommends are 19 plugin and -dev packages the local cluster does not load
setup-slurm:
	$(call install_missing,$(SLURM_PACKAGES),--no-install-recommends)

setup-lammps:
	$(call install_missing,$(LAMMPS_PACKAGES),--no-install-recommends)
	@$(MAKE) --no-print-directory build/lmp_granshear

## build/lmp_granshear: Debian's LAMMPS library with the pair style granshear/lsd (tangential_spring, own spin)
build/lmp_granshear: yade_scripts/lammps_pair/lmp_granshear.cpp
	@mkdir -p build
	mpicxx -O2 -std=c++14 -I/usr/include/lammps -o $@.$$$$.tmp $< -llammps && mv -f $@.$$$$.tmp $@

## study: the study of PROFILE (quick | paper | paper_equivalent) end to end: table, runs, report;
##        SCENE=sbc runs the baffled box's study of that profile instead.  The report is written
##        from what is complete even when runs did not all complete (a failed line, TIME_LIMIT);
##        make then exits with the runs' status, and `make study` again runs only the rest
study: | setup
	@$(MAKE) --no-print-directory runs; rc=$$?; \
	$(MAKE) --no-print-directory report || exit $$?; \
	if [ $$rc -ne 0 ]; then echo "granshear: not every run is complete (above); $(REPORT) holds those that are;" \
	    "make study again runs the rest"; fi; exit $$rc

$(STUDY)/study.table: studies/profiles.py yade_scripts/parameters.py | setup
	$(PYTHON) studies/profiles.py table $(STUDY_NAME) $@

## runs: run the lines of the study table that have no complete result yet; TABLE=path runs that
##       table instead (its results beside it), e.g. the calibration's next runs
RUN_TABLE := $(if $(TABLE),$(TABLE),$(STUDY)/study.table)
RUN_DIR   := $(if $(TABLE),$(dir $(TABLE)),$(STUDY))
runs: $(RUN_TABLE) | setup
	@$(if $(TABLE),,$(PYTHON) studies/profiles.py expected-error $(STUDY_NAME))
ifeq ($(BACKEND),slurm)
	$(PYTHON) studies/slurm.py submit $< $(RUN_DIR) --scene-kind $(SCENE) --margin $(SLURM_MARGIN) --wait
else
	$(PYTHON) studies/run_batch.py $< $(RUN_DIR) --jobs $(JOBS) --scene $(SCRIPT) --scene-kind $(SCENE) $(LIMIT)
endif

## report: figures and tables from whatever results exist (Lees-Edwards, and the baffled
##         box's results/sbc_PROFILE for Fig. 9 when they exist), beside the FT4 experiments
report: | setup
	$(PYTHON) -m granshear_analysis report $(RESULTS)/$(PROFILE) --sbc $(RESULTS)/sbc_$(PROFILE) \
	    --ft4 data/ft4 --out $(REPORT)

## ft4: the FT4 shear-cell analysis alone (Tables 2 and 3, yield-locus figures)
ft4: | setup
	$(PYTHON) -m granshear_analysis ft4 data/ft4/points.csv --compare data/ft4/published_tables.csv --out report/ft4

## test: the test suite (pytest; drives YADE as a subprocess)
test: | setup
	$(PYTHON) -m pytest -q tests

## test-slurm: the study tables on a real local SLURM cluster (installs slurm-wlm and munge;
##             starts and stops munged, slurmctld and slurmd itself), then the 1-vs-2-core figure
test-slurm: | setup setup-slurm
	$(PYTHON) -m pytest -q tests_slurm
	$(PYTHON) studies/slurm_scale.py

## crosscheck: LAMMPS as the reference engine (installs Debian's lammps): the exporter read
##             back, and a tiny run of the same physics in both engines
crosscheck: | setup setup-lammps
	$(PYTHON) -m pytest -q tests_lammps

## bench: the scene's throughput against the bare YADE loop, then the profiles' cost
bench: | setup
	GRANSHEAR_RESULTS=$(RESULTS) OMP_NUM_THREADS=1 yade -n -j1 -x yade_scripts/bench.py N=500
	$(PYTHON) studies/profiles.py cost --jobs $(JOBS) --bench $(RESULTS)/bench.json

## bench-lammps: the cost of a step of each LAMMPS pair the reference scene runs (pair granular, the
##               own-spin torque in Python and in granshear/lsd's C++, the spring kept), on one N 2000 cell
bench-lammps: | setup setup-lammps
	$(PYTHON) studies/bench_lammps.py --out $(RESULTS)/bench_lammps/bench_lammps.json

## stability: stiff and extreme cases -> results/stability/stability.md
stability: | setup
	$(PYTHON) studies/stability.py $(RESULTS)/stability --jobs $(JOBS)

## error-vs-runtime: the accuracy-cost frontier (long: resumes from checkpoints), then its
##                   tables and plot; the summary tables are also written to studies/reference,
##                   and the runs they hold are taken from there, not rerun (REMEASURE=1 reruns
##                   them all, REMEASURE=c1_fin,c1_q-* those named or matched)
error-vs-runtime: $(RESULTS)/frontier/study.table | setup
	-$(PYTHON) studies/run_batch.py $< $(RESULTS)/frontier --jobs $(JOBS) $(LIMIT)
	$(PYTHON) studies/frontier.py analyse $(RESULTS)/frontier --reference-out studies/reference --jobs $(JOBS)

# the runs the committed tables hold are not run again (REMEASURE=1 runs them too, REMEASURE=c1_fin,... those)
$(RESULTS)/frontier/study.table: studies/frontier.py studies/profiles.py yade_scripts/parameters.py studies/reference/frontier.csv \
                                 $(if $(REMEASURE),FORCE) | setup
	$(PYTHON) studies/frontier.py table $@ $(if $(REMEASURE),--remeasure='$(REMEASURE)')

FORCE:

## law-comparison: every runnable YADE law against LAMMPS with the paper-like model (issue 3;
##                 resumable), then its tables; the summary tables also go to studies/reference
law-comparison: $(RESULTS)/lawcompare/yade.table | setup setup-lammps
	-$(PYTHON) studies/run_batch.py $(RESULTS)/lawcompare/lammps.table $(RESULTS)/lawcompare --jobs $(JOBS) \
	    --scene yade_scripts/lammps_shear.py --scene-kind lammps
	-$(PYTHON) studies/run_batch.py $< $(RESULTS)/lawcompare --jobs $(JOBS)
	-$(PYTHON) studies/run_batch.py $(RESULTS)/lawcompare/sbc.table $(RESULTS)/lawcompare --jobs $(JOBS) \
	    --scene yade_scripts/sbc_shear.py --scene-kind sbc
	$(PYTHON) studies/lawcompare.py analyse $(RESULTS)/lawcompare --reference-out studies/reference

$(RESULTS)/lawcompare/yade.table: studies/lawcompare.py yade_scripts/parameters.py | setup
	$(PYTHON) studies/lawcompare.py tables $(RESULTS)/lawcompare

## reproduce: the Table 5 campaign at 100 1/s (studies/campaign.py, issue 19): runs what the committed
##            run table studies/reference/table5_runs.jsonl lacks for STAGES (1: mu_r 0, 2: mu_r 0.1,
##            3: more seeds, 4: mu_r 0.2), whole series first, as many as fit TIME_LIMIT, from a clean
##            worktree of HEAD; each complete run's row goes into the run table; then its report;
##            BACKEND=slurm submits every missing line as one job array and waits (docs/SLURM.md)
STAGES ?= 1
reproduce: | setup
	@$(PYTHON) studies/campaign.py run $(RESULTS)/reproduce --stages $(STAGES) --jobs $(JOBS) \
	  $(if $(filter slurm,$(BACKEND)),--backend slurm --margin $(SLURM_MARGIN),$(LIMIT)); rc=$$?; \
	$(PYTHON) studies/campaign.py report --out report/reproduce || exit $$?; exit $$rc

## reproduce-lammps: the STAGES (1, 2, 4: mu_r 0, 0.1, 0.2; 3: more seeds; 5: mu_r 0 at 0.6 x Table 5's mu_s; 6: mu_r 0,
##                   the tangential spring kept; 7, 8: mu_r 0.1, 0.2, kept, eq. 5 on the own spin) in the
##                   LAMMPS reference scene (the paper's springs and dashpots, with rolling sds at
##                   mu_r > 0), into studies/reference/table5_lammps_runs.jsonl
reproduce-lammps: | setup setup-lammps
	$(PYTHON) studies/campaign.py run $(RESULTS)/reproduce_lammps --engine lammps --stages $(STAGES) --jobs $(JOBS) $(LIMIT)

## attribution: the screen of the candidate causes of the gap to the paper (studies/attribution.py,
##              issue 20): runs what studies/reference/attribution_runs.jsonl lacks for SEEDS, from a
##              clean worktree of HEAD, collects the rows, writes docs/PAPER_COMPARISON.md;
##              SCENE=lammps: its readings in LAMMPS with the paper's dashpots (LAMMPS_VARIANTS,
##              into attribution_lammps_runs.jsonl); VARIANTS=a,b: only those variants (default: every
##              one of the engine); TO_TARGET=1: each variant short of the SE target to the seeds its
##              measured scatter needs (one without rows to SEEDS)
SEEDS ?= 1,2
VARIANTS ?=
TO_TARGET ?=
ATTRIBUTION_ENGINE := $(if $(filter lammps,$(SCENE)),lammps,yade)
ATTRIBUTION_DIR := $(RESULTS)/attribution$(if $(filter lammps,$(SCENE)),_lammps)
attribution: | setup $(if $(filter lammps,$(SCENE)),setup-lammps)
	$(PYTHON) studies/attribution.py table $(ATTRIBUTION_DIR)/study.table --seeds $(SEEDS) --engine $(ATTRIBUTION_ENGINE) \
	  $(if $(VARIANTS),--variants $(VARIANTS)) $(if $(TO_TARGET),--to-target)
	-$(PYTHON) studies/run_batch.py $(ATTRIBUTION_DIR)/study.table $(ATTRIBUTION_DIR) --jobs $(JOBS) --pinned $(LIMIT) \
	  --estimates $(ATTRIBUTION_DIR)/study.estimates.json \
	  $(if $(filter lammps,$(SCENE)),--scene $(SCRIPT) --scene-kind lammps)
	$(PYTHON) studies/attribution.py collect $(ATTRIBUTION_DIR) --engine $(ATTRIBUTION_ENGINE)
	$(PYTHON) studies/attribution.py analyse

## calibrate: which (mu_s, mu_r) match MATERIAL's measured mu_i (and solid fraction) in DATA, against the
##            committed campaign table (granshear_analysis calibrate) -> report/calibrate; calibrate-runs:
##            its proposed next series as a study table with their cost (make runs TABLE=... runs them)
MATERIAL ?= C200
DATA ?= data/ft4
calibrate: | setup
	$(PYTHON) -m granshear_analysis calibrate $(DATA) --material $(MATERIAL) --out report/calibrate

calibrate-runs: report/calibrate/next_runs.csv | setup
	$(PYTHON) studies/campaign.py next-runs $< $(RESULTS)/calibrate/study.table --jobs $(JOBS)

## cost: the estimated cost of every profile on this machine
cost: | setup
	$(PYTHON) studies/profiles.py cost --jobs $(JOBS) --bench $(RESULTS)/bench.json
	$(PYTHON) studies/campaign.py cost --jobs $(JOBS) --results $(RESULTS)/reproduce

## render-check: the FT4 page (make ft4's report/ft4/index.html) opened in headless Chromium (installs Debian's
##               chromium): every figure must load and show; CI runs it
render-check: | setup
	$(call install_missing,chromium,--no-install-recommends)
	$(PYTHON) -m granshear_analysis ft4 data/ft4/points.csv --compare data/ft4/published_tables.csv --out report/ft4
	$(PYTHON) studies/render_check.py report/ft4/index.html --screenshot report/ft4/screenshot.png

## params: the run parameters, their defaults and allowed ranges
params:
	@cd yade_scripts && $(PYTHON) -c "import parameters; print(parameters.describe())"

clean:
	rm -rf $(RESULTS) report .pytest_cache
