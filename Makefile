# The two set-up-free entry points: `make demo` and `make test` create .venv when it is missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv test demo bench lint notebooks lab clean

venv: $(STAMP)

$(STAMP): pyproject.toml aeroelastic/version.py  # the installed metadata carries the version
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,bench]"
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup

# The paper's inflow model by default (about 2 minutes on 2 cores: the free-wake baseline, then
# the optimal control with its transfer matrix); make demo INFLOW=drees runs in about 10 s.
INFLOW ?= free-wake
DEMO_NOTE = $(if $(filter drees,$(INFLOW)),Drees stand-in for the paper's free wake,$(INFLOW) inflow)

demo: $(STAMP)
	@echo "== mu = 0.3 baseline ($(DEMO_NOTE))"
	@mkdir -p build/demo
	$(BIN)/rotorvib solve --mu 0.3 --inflow $(INFLOW) --out build/demo/baseline.nc --overwrite
	@echo "== beside the paper's Table 2a (free wake)"
	@$(BIN)/python -c "from aeroelastic.app import paper_comparison; from aeroelastic.results import netcdf_io; \
	print(paper_comparison.table2a_hub_vibration(netcdf_io.read_dataset('build/demo/baseline.nc')).round(2))"
	@echo "== mu = 0.3 optimal 2,3/rev flap + lag stiffness beside the paper's Table 6 ($(DEMO_NOTE))"
	$(BIN)/rotorvib optimize --mu 0.3 --inflow $(INFLOW) --devices flap,lag

# The study notebooks run with their outputs into build/notebooks/ (quick, Drees inflow: about
# 2 minutes); NOTEBOOKS_ARGS="--full --inflow free-wake" for the paper's resolution.
notebooks: $(STAMP)
	$(BIN)/python study_notebooks/build_notebooks.py --execute build/notebooks $(NOTEBOOKS_ARGS)

# JupyterLab on the study notebooks (installs the notebooks extra: jupyterlab, ipywidgets).
lab: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[notebooks]"
	$(BIN)/jupyter lab study_notebooks

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
