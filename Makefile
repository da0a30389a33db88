# Two entry points for a fresh machine: `make demo` and `make test`. Each creates .venv
# (Python 3.12 + the pinned ROS 2 Jazzy wheels) when it is missing or out of date.
SHELL := /bin/bash
VENV := .venv
PY312 := $(shell for p in $$HOME/.pyenv/versions/3.12.*/bin/python3 python3.12; do $$p -c "import sys; assert sys.version_info[:2] == (3, 12)" 2>/dev/null && { echo $$p; break; }; done)
STAMP := $(VENV)/.fhmm_ros-installed
RUN := source $(VENV)/bin/activate && export AMENT_PREFIX_PATH=$$VIRTUAL_ENV &&

.PHONY: venv demo imitation test lint bench lock clean

venv: $(STAMP)

$(STAMP): requirements.txt setup.py package.xml
	@test -n "$(PY312)" || { echo "Python 3.12 not found (need python3.12 or pyenv 3.12.x)"; exit 1; }
	test -x $(VENV)/bin/python || $(PY312) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

# The ROS demo (recognise and perform the library's motions), then the closed imitation loop:
# recorded human takes -> recognizer -> generator -> simulated OP3 -> recognizer.
demo: $(STAMP)
	$(RUN) export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST MUJOCO_GL=egl && \
	  python -m fhmm_ros.tools.ros_demo && \
	  python -m fhmm_ros.tools.imitation_demo --labels squat1Reps kickLFront1Reps \
	    throwBasketball rotateArmsBothBackward1Reps

imitation: $(STAMP)
	$(RUN) export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST MUJOCO_GL=egl && \
	  python -m fhmm_ros.tools.imitation_demo

test: $(STAMP)
	$(RUN) python -m pytest -q $(PYTEST_ARGS)

lint: $(STAMP)
	$(RUN) python -m pytest -q -m linter

bench: $(STAMP)
	$(RUN) for b in bench/*.py; do python $$b || exit 1; done

lock:
	rm -rf /tmp/fhmm_ros-lock && $(PY312) -m venv /tmp/fhmm_ros-lock
	/tmp/fhmm_ros-lock/bin/pip install --quiet --upgrade pip
	/tmp/fhmm_ros-lock/bin/pip install --quiet --dry-run --ignore-installed --report /tmp/fhmm_ros-lock/report.json -r requirements.in
	/tmp/fhmm_ros-lock/bin/python .ci/lock.py /tmp/fhmm_ros-lock/report.json > requirements.txt

clean:
	rm -rf $(VENV) build install log .pytest_cache
