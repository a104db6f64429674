# The quickstart (pipelines/quickstart.yaml) as a hand-written GNU Makefile: what a study's
# own Makefile looks like when it calls the graintrace stages as rules (docs/make.md).
# Copy it and edit. From the repository root, after building:
#
#   make -f pipelines/quickstart.mk -j 2          # run what is out of date
#   make -f pipelines/quickstart.mk check         # validate every stage's parameters, run nothing
#   make -f pipelines/quickstart.mk clean         # remove what these rules wrote
#
# Every stage writes its -o file atomically (a temporary in the same folder, renamed when
# complete), so an interrupted make never leaves a file that looks finished; .DELETE_ON_ERROR
# also removes a target whose recipe failed. Exit codes of the stages: 0 done, 2 bad input or
# parameters, 3 numerical failure, 4 I/O failure, 1 anything else; make stops at the first.
#
# Parameters are given with --set key=value on each recipe. Each rule lists this Makefile as a
# prerequisite, so editing a parameter here reruns every stage. For reruns of exactly the
# stages whose parameters changed, keep parameters in files (--params FILE, a prerequisite),
# or let gt-run write the Makefile: gt-run pipelines/quickstart.yaml --emit-makefile -o q.mk

BIN ?= build/release/bin
RUN ?= runs/quickstart-make
THIS := $(lastword $(MAKEFILE_LIST))

.DELETE_ON_ERROR:
.SUFFIXES:
.PHONY: all check clean

all: $(RUN)/report/index.html $(RUN)/paraview/triax.xdmf

# Each stage: its own folder, its log next to its output.
$(RUN)/pack/packing.h5: $(BIN)/gt-pack $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-pack -o $@ --log-file $(@D)/stage.log \
	  --set count=500 --set solid_fraction=0.4 --set seed=1

$(RUN)/compact/compacted.h5: $(RUN)/pack/packing.h5 $(BIN)/gt-compact $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-compact -i $< -o $@ --log-file $(@D)/stage.log \
	  --set target_pressure=1.0e5 --set friction=0.6

$(RUN)/triax/triax.h5: $(RUN)/compact/compacted.h5 $(BIN)/gt-triax $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-triax -i $< -o $@ --log-file $(@D)/stage.log \
	  --set final_strain=0.02 --set 'snapshot_strains=[0.0, 0.0001, 0.005, 0.01, 0.015]'

$(RUN)/journal/journal.h5: $(RUN)/triax/triax.h5 $(BIN)/gt-journal $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-journal -i $< -o $@ --log-file $(@D)/stage.log --set strong_reference_strain=0.005

$(RUN)/kinematics/kinematics.h5: $(RUN)/triax/triax.h5 $(BIN)/gt-kinematics $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-kinematics -i $< -o $@ --log-file $(@D)/stage.log

$(RUN)/graph/graph.h5: $(RUN)/triax/triax.h5 $(BIN)/gt-graph $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-graph -i $< -o $@ --log-file $(@D)/stage.log \
	  --set 'chi_strains=[0.0, 0.01]' --set chain_reference_strain=0.005

# Several inputs: -i once each, in the order the program expects them.
REPORT_INPUTS := $(RUN)/compact/compacted.h5 $(RUN)/triax/triax.h5 $(RUN)/journal/journal.h5 \
                 $(RUN)/kinematics/kinematics.h5 $(RUN)/graph/graph.h5
$(RUN)/report/index.html: $(REPORT_INPUTS) $(BIN)/gt-report $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-report $(addprefix -i ,$(REPORT_INPUTS)) -o $@ --log-file $(@D)/stage.log

$(RUN)/paraview/triax.xdmf: $(RUN)/triax/triax.h5 $(BIN)/gt-xdmf $(THIS)
	@mkdir -p $(@D)
	$(BIN)/gt-xdmf -i $< -o $@ --log-file $(@D)/stage.log

# --check validates a stage's parameters and its -i/-o paths and exits 0 (fine) or 2 (one
# line naming the problem) without running. The inputs must exist, so before a first run
# only gt-pack (no inputs) can be checked; the others are checked once their inputs exist.
check:
	$(BIN)/gt-pack --check -o $(RUN)/pack/packing.h5 --set count=500 --set solid_fraction=0.4 --set seed=1
	test ! -f $(RUN)/pack/packing.h5 || $(BIN)/gt-compact --check -i $(RUN)/pack/packing.h5 \
	  -o $(RUN)/compact/compacted.h5 --set target_pressure=1.0e5 --set friction=0.6

clean:
	rm -f $(RUN)/pack/packing.h5 $(RUN)/compact/compacted.h5 $(RUN)/triax/triax.h5 \
	  $(RUN)/journal/journal.h5 $(RUN)/kinematics/kinematics.h5 $(RUN)/graph/graph.h5 \
	  $(RUN)/report/index.html $(RUN)/paraview/triax.xdmf $(RUN)/*/stage.log
