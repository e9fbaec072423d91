# The two commands of the README are `make demo` and `make test`; both set up what is missing
# first (Debian packages, .venv, catkin_make), so they work from a fresh clone.
SHELL := /bin/bash
.DEFAULT_GOAL := help
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
IN_ENV := cd $(ROOT) && source env.sh &&

.PHONY: help setup test unit rostest demo lint bench clean

help:
	@echo "make demo    run the paper's multi-robot example (sets everything up first)"
	@echo "make test    run every unit test and rostest, then print 'N passed, N failed'"
	@echo "make unit    unit tests only (pytest, no roscore)"
	@echo "make lint    ruff, then mypy on the cores (pyproject.toml [tool.mypy])"
	@echo "make bench NAME=synthesis|sim|navigation|executor|mission|hosts"
	@echo "make setup   only the set-up step"

setup:
	@tools/setup.sh

test: setup
	@$(IN_ENV) tools/run_tests.sh

unit: setup
	@$(IN_ENV) python -m pytest -q src/*/test/unit

demo: setup
	@$(IN_ENV) tools/demo.sh

lint: setup
	@$(IN_ENV) ruff check . && mypy

bench: setup
	@$(IN_ENV) bench/run $(NAME)

clean:
	rm -rf build devel install
