#!/usr/bin/env bash
# ThreadSanitizer run of the RPC solver-thread tests: the solver thread with a scripted backend
# (test/rpc_rt/test_solver_thread.cpp) and the C API's asynchronous request/poll with the real IPOPT solver in
# the worker (test/rpc_rt/test_rpc_capi.cpp).  Only the sources these tests need are compiled, with
# -fsanitize=thread, into their own folder ($BUILD-tsan-rpc, incremental), so the first run takes about two
# CPU-minutes and later runs seconds.  Any ThreadSanitizer report fails the test.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
OUT="${CHEETAH_TSAN_BUILD:-$ROOT/${BUILD:-build}-tsan-rpc}"
for pkg in eigen3 ipopt yaml-cpp gtest_main; do
    if ! pkg-config --exists "$pkg"; then
        echo "SKIP tsan_solver_thread: pkg-config cannot find $pkg"
        exit 0
    fi
done
if ! echo 'int main(){}' | g++ -x c++ -fsanitize=thread -o /dev/null - 2>/dev/null; then
    echo "SKIP tsan_solver_thread: the compiler cannot link -fsanitize=thread"
    exit 0
fi

SRCS="lib/src/rpc/solver_thread.cpp lib/src/rpc/problem_builder.cpp lib/src/rpc/segmentation.cpp
      lib/src/rpc/rpc_config.cpp lib/src/rpc/delay_compensation.cpp lib/src/rpc/warm_start.cpp
      lib/src/rpc/rpc_plan.cpp lib/src/control/solution_filter.cpp lib/src/control/gait_switch_policy.cpp
      lib/src/rpc/ipopt_backend.cpp lib/src/rpc/rpc_solver.cpp lib/src/rpc/rpc_nlp.cpp
      lib/src/rpc/ipopt_adapter.cpp lib/src/rpc/solve_status.cpp lib/src/rpc/kkt_ma27.cpp lib/src/rpc/sparse_ldl.cpp
      lib/src/heuristics/heuristics.cpp lib/src/heuristics/heuristic_params.cpp
      lib/src/gait/gait_table.cpp lib/src/model/robot_model.cpp lib/src/model/kinematics.cpp
      lib/src/rpc/rpc_instance_json.cpp lib/src/config/config_reader.cpp lib/src/config/data_files.cpp
      lib/src/capi/common_capi.cpp lib/src/capi/rpc_capi.cpp lib/src/rpc/tracking_feedback.cpp
      lib/src/control/rpc_scheduler.cpp"
TESTS="test/rpc_rt/test_solver_thread.cpp test/rpc_rt/test_rpc_capi.cpp"
LOG="$OUT/build.log"
mkdir -p "$OUT"
# A small make file: objects depend on their headers (-MMD), two jobs at most.
make -s -j2 -f - OUT="$OUT" SRCS="$SRCS" TESTS="$TESTS" >"$LOG" 2>&1 <<'MK'
CXXFLAGS := -std=c++17 -O1 -g -fsanitize=thread -fPIC -MMD -MP -Ilib/include -Ilib/src -I. \
            $(shell pkg-config --cflags eigen3 ipopt yaml-cpp gtest)
LIBS := $(shell pkg-config --libs ipopt yaml-cpp gtest_main) -lcamd -lpthread
OBJS := $(patsubst %.cpp,$(OUT)/%.o,$(SRCS) $(TESTS))
$(OUT)/test_rpc_threads_tsan: $(OBJS)
	g++ -fsanitize=thread -o $@ $^ $(LIBS)
$(OUT)/%.o: %.cpp
	@mkdir -p $(@D)
	g++ $(CXXFLAGS) -c $< -o $@
-include $(OBJS:.o=.d)
MK
if [[ $? -ne 0 ]]; then
    tail -20 "$LOG"
    echo "FAIL tsan_solver_thread: build failed (log in $LOG)"
    exit 1
fi
REPORT="$OUT/tsan.log"
# halt_on_error: the first race ends the run with a non-zero status; second_deadlock_stack for lock reports.
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 log_path=$REPORT.$$" \
    "$OUT/test_rpc_threads_tsan" --gtest_brief=1 >"$OUT/test.out" 2>&1
rc=$?
reports=$(cat "$REPORT.$$".* 2>/dev/null | grep -c "WARNING: ThreadSanitizer")
if [[ $rc -eq 0 && $reports -eq 0 ]]; then
    echo "PASS tsan_solver_thread ($(grep -o '[0-9]* tests' "$OUT/test.out" | head -1), no ThreadSanitizer report)"
    rm -f "$REPORT.$$".*
    exit 0
fi
cat "$REPORT.$$".* 2>/dev/null | head -60
tail -20 "$OUT/test.out"
echo "FAIL tsan_solver_thread: exit status $rc, $reports ThreadSanitizer report(s) (in $REPORT.$$.*)"
exit 1
