# roboroos: one entry point. `make test` brings up everything it needs, then runs the suite.
#   make setup   .venv with pinned deps, roboroos_msgs built into it, the Python packages editable
#   make test    setup + the whole test suite (what CI runs)
#   make match   setup + a short default match (scripts/match.py)
# Each setup step is a stamp file, so a second run with nothing changed does nothing.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
VPY := $(VENV)/bin/python
PKGS := roboroos_common roboroos_sim roboroos_vision roboroos_maps roboroos_robot roboroos_bringup \
        roboroos_eval roboroos_arena
MSG_SRCS := $(wildcard src/roboroos_msgs/msg/*.msg src/roboroos_msgs/srv/*.srv) \
            src/roboroos_msgs/CMakeLists.txt src/roboroos_msgs/package.xml
PKG_META := $(foreach p,$(PKGS),src/$(p)/setup.py src/$(p)/setup.cfg src/$(p)/package.xml \
            $(wildcard src/$(p)/config/*.yaml))
MSG_BUILD := build/roboroos_msgs

export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export RMW_IMPLEMENTATION := rmw_fastrtps_cpp

# fail STEP LOG: say which step broke and show the end of its log.
fail = { echo "make: setup step '$(1)' FAILED; last lines of $(2):" >&2; tail -n 40 $(2) >&2; exit 1; }

.PHONY: setup test match lint clean
setup: $(VENV)/.stamp-pkgs

$(VENV)/.stamp-deps: requirements.txt
	@echo "[setup 1/3] python venv + pinned requirements -> $(VENV)"
	@test -n "$(PYTHON)" || { echo "make: no python3.11 on PATH" >&2; exit 1; }
	@command -v cc >/dev/null || { echo "make: no C compiler (apt-get install build-essential)" >&2; exit 1; }
	@mkdir -p build
	@test -x $(VPY) || $(PYTHON) -m venv $(VENV)
	@$(VPY) -m pip install --disable-pip-version-check -q -r requirements.txt > build/pip.log 2>&1 \
	  || $(call fail,pip install -r requirements.txt,build/pip.log)
	@touch $@

$(VENV)/.stamp-msgs: $(VENV)/.stamp-deps $(MSG_SRCS)
	@echo "[setup 2/3] build roboroos_msgs (rosidl, cmake) -> $(VENV)"
	@rm -rf $(MSG_BUILD) && mkdir -p $(MSG_BUILD)
	@export AMENT_PREFIX_PATH=$(abspath $(VENV)) CMAKE_PREFIX_PATH=$(abspath $(VENV)) \
	        PATH=$(abspath $(VENV))/bin:$$PATH; \
	  { cmake -S src/roboroos_msgs -B $(MSG_BUILD) -DCMAKE_INSTALL_PREFIX=$(abspath $(VENV)) \
	      -DPython3_EXECUTABLE=$(abspath $(VPY)) -DBUILD_TESTING=OFF \
	    && cmake --build $(MSG_BUILD) -j 2 && cmake --install $(MSG_BUILD); } > $(MSG_BUILD).log 2>&1 \
	  || $(call fail,build roboroos_msgs,$(MSG_BUILD).log)
	@touch $@

$(VENV)/.stamp-pkgs: $(VENV)/.stamp-msgs $(PKG_META) scripts/link_ros_executables.py
	@echo "[setup 3/3] install $(PKGS) editable, lib/<pkg>/<exe> links, ament prefix"
	@$(VPY) -m pip install --disable-pip-version-check -q --no-deps --no-build-isolation \
	    $(foreach p,$(PKGS),-e src/$(p)) > build/pkgs.log 2>&1 \
	  || $(call fail,pip install -e src/*,build/pkgs.log)
	@$(VPY) scripts/link_ros_executables.py $(addprefix src/,$(PKGS)) > build/links.log 2>&1 \
	  || $(call fail,link lib/<pkg>/<exe>,build/links.log)
	@touch $@

test: setup
	@$(VPY) -m pytest

lint: setup
	@$(VENV)/bin/ruff check src tests scripts

match: setup
	@$(VPY) scripts/match.py

clean:
	rm -rf build $(VENV)
