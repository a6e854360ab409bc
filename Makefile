# Two commands on a fresh machine with only Python 3.11: `make demo`, `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test test-slow bench bench-logs bench-heldout clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m bridge demo --out out/demo

# Test files run on every core (pytest-xdist), each file on one worker, so
# its module fixtures are built once.
test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadfile

# The long cases make test leaves out (@pytest.mark.slow): the full switch
# matrix of the agreement test, long explorations, large offices.
test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow -n auto --dist loadfile

bench: $(STAMP)
	PYTHONPATH=. $(PY) benchmarks/bench_abducer.py --timeout 150
	PYTHONPATH=. $(PY) benchmarks/seed_table.py

# Every shared laser log replayed and scored against its truth (about 4 min).
bench-logs: $(STAMP)
	PYTHONPATH=. $(PY) benchmarks/bench_replay.py

# The fixed held-out lists of random and wild offices (benchmarks/bench_heldout.py:
# 40 explorations, half an hour or more on 2 cores).
bench-heldout: $(STAMP)
	PYTHONPATH=. $(PY) benchmarks/bench_heldout.py --workers 2 --out out/heldout \
	    --sets "held-out,fresh held-out,fresh held-out 6,held-out wild"

clean:
	rm -rf $(VENV) out .pytest_cache
