# Set-up and the two commands of the README. Each target creates or reuses .venv.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV) || python3 -m venv $(VENV)

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/manip scenes --set experiment
	$(BIN)/manip repertoire --agent nexi --explain
	$(BIN)/manip plan --all --set experiment
	$(BIN)/manip plan --object cylinder --orientation upright --support floor --receiver bin
	$(BIN)/manip plan --object ring_on_rope --orientation upright --support hang --receiver xylo --top 2
	$(BIN)/manip explain --object box_with_handles --orientation flat --support hang --receiver xylo
	$(BIN)/manip explain --object box_with_handles --orientation flat --support hang --receiver xylo --step 3 --value 'Push and Collect' --full
	@mkdir -p report; if command -v dot >/dev/null; then \
	  $(BIN)/manip explain --object box_with_handles --orientation flat --support hang --receiver xylo --step 7 \
	    --format dot --png report/scenario_d_step_7.png >/dev/null && echo "drew report/scenario_d_step_7.png"; \
	else echo "Graphviz is not installed (apt-get install graphviz): no explanation picture drawn"; fi
	$(BIN)/manip simcheck --object box_with_handles --orientation flat --support table --receiver human
	$(BIN)/manip evaluate --repeats 3 --seed 3 --noise-scale 6 --workers 2 --out report --db report/trials.sqlite3
	@echo "The reasoner as a service: $(BIN)/manip serve  -- then the viewer at http://127.0.0.1:8765/ in a browser, the JSON API at http://127.0.0.1:8765/v1/ (docs/service.md)"

# the tests run on every core (pytest-xdist; a module marked xdist_group stays on one worker, so its
# module fixtures are computed once); -rs lists what was skipped and why. Bytecode is written
# (__pycache__, ignored by git) even where the environment sets PYTHONDONTWRITEBYTECODE: else each
# worker and each `manip` a test starts compiles the project anew (collecting 5.4 s -> 2.3 s a worker)
test: $(STAMP)
	PYTHONDONTWRITEBYTECODE= $(BIN)/python -m pytest -q -rs -n auto --dist loadgroup

bench: $(STAMP)
	$(BIN)/python bench/bench_cli.py
	$(BIN)/python bench/bench_plan.py
	$(BIN)/python bench/bench_explain.py
	$(BIN)/python bench/bench_rank.py
	$(BIN)/python bench/bench_sim.py
	$(BIN)/python bench/bench_train.py
	$(BIN)/python bench/bench_evaluate.py

clean:
	rm -rf $(VENV) build *.egg-info
