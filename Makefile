# pepper-tour: one-command setup, tests, benchmarks and the simulated tour.
SHELL := /bin/bash
.DEFAULT_GOAL := help
PYTEST_ARGS ?=

.PHONY: help setup build test bench tour scenarios fuzz chaos soak clean distclean
TOURS ?= 20
FUZZ_EXAMPLES ?= 60

help:
	@echo "make setup   - install the toolchain, .venv with ROS 2 Jazzy wheels, build the workspace (idempotent)"
	@echo "make test    - setup when needed, then every test in an isolated ROS domain"
	@echo "make bench   - run the benchmarks, write bench/results.json and bench/results.md"
	@echo "make tour    - run the simulated museum tour (the run folder gets report.html and report.png)"
	@echo "make scenarios - every simulated visitor scenario as a whole tour; table of outcomes and durations"
	@echo "make fuzz    - fuzz every interface of the running system (FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) cases each)"
	@echo "make chaos   - kill each node in turn during tours; table of restart times and tour outcomes"
	@echo "make soak    - TOURS=$(TOURS) tours back to back; memory, descriptors, threads, shared memory"
	@echo "make clean   - remove build/, install/, log/ (keeps .venv)"

setup:
	@bash tools/setup.sh

build: setup

test: setup
	@bash tools/run_tests.sh $(PYTEST_ARGS)

bench: setup
	@./dec python tools/bench.py

tour: setup
	@./dec launch tour_sim

scenarios: setup
	@./dec python tools/scenarios.py $(SCENARIOS)

fuzz: setup
	@FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) bash tools/run_tests.sh tests/test_fuzz_interfaces.py -s -q

chaos: setup
	@./dec python tools/chaos.py

soak: setup
	@./dec python tools/soak.py --tours $(TOURS)

clean:
	rm -rf build install log

distclean: clean
	rm -rf .venv
