#!/usr/bin/env bash
# lcm-spy.sh: builds the project's LCM types jar and starts lcm-spy with it, so every channel decodes.
# Debian's /usr/bin/lcm-spy passes -Xincgc, which Java 17 refuses; this calls the Spy class directly.
#
# usage: scripts/lcm-spy.sh [--lcm-url URL] [--build DIR] [--check]
#   --lcm-url URL   default udpm://239.255.76.67:7667?ttl=0 (must match the processes')
#   --build DIR     build folder holding lcmtypes/cheetah_lcmtypes.jar (default: $BUILD or build)
#   --check         do not open the window: list the message classes lcm-spy's class discovery finds in
#                   the jar and fail unless every lcmtypes/*.lcm type is among them
# Environment: LCM_JAR (default /usr/share/java/lcm.jar), JCHART_JAR (default /usr/share/java/jchart2d.jar).
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${BUILD:-build}"
LCM_URL="udpm://239.255.76.67:7667?ttl=0"
CHECK=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --lcm-url) [[ $# -ge 2 ]] || { echo "lcm-spy.sh: --lcm-url needs a value" >&2; exit 2; }; LCM_URL="$2"; shift 2 ;;
        --lcm-url=*) LCM_URL="${1#--lcm-url=}"; shift ;;
        --build) [[ $# -ge 2 ]] || { echo "lcm-spy.sh: --build needs a value" >&2; exit 2; }; BUILD_DIR="$2"; shift 2 ;;
        --check) CHECK=1; shift ;;
        -h|--help) sed -n '2,/^set -u/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "lcm-spy.sh: unknown option '$1'" >&2; exit 2 ;;
    esac
done
LCM_JAR="${LCM_JAR:-/usr/share/java/lcm.jar}"
JCHART_JAR="${JCHART_JAR:-/usr/share/java/jchart2d.jar}"
TYPES_JAR="$BUILD_DIR/lcmtypes/cheetah_lcmtypes.jar"
for jar in "$LCM_JAR" "$JCHART_JAR"; do
    [[ -f "$jar" ]] || { echo "lcm-spy.sh: $jar not found (install liblcm-java and libjchart2d-java, or set LCM_JAR/JCHART_JAR)" >&2; exit 1; }
done
command -v java > /dev/null || { echo "lcm-spy.sh: java not found (install a JRE, e.g. openjdk-17-jre)" >&2; exit 1; }
# The build folder needs its lib/ for the C types archive built alongside the jar.
mkdir -p "$BUILD_DIR/lib"
if ! make -s BUILD="$BUILD_DIR" lcmtypes > "$BUILD_DIR/lcmtypes-build.log" 2>&1; then
    echo "lcm-spy.sh: building the LCM types failed; see $BUILD_DIR/lcmtypes-build.log" >&2
    exit 1
fi
CP="$LCM_JAR:$JCHART_JAR:$TYPES_JAR"

if [[ $CHECK -eq 1 ]]; then
    found="$(java -cp "$CP" lcm.util.ClassDiscoverer 2>/dev/null | awk '$1 ~ /cheetah_lcmtypes.jar$/ && $2 == "class" {print $3}' | sort -u)"
    status=0
    for f in lcmtypes/*.lcm; do
        t="cheetah.$(basename "$f" .lcm)"
        if grep -qx "$t" <<< "$found"; then echo "found $t"; else echo "MISSING $t" >&2; status=1; fi
    done
    exit $status
fi
exec java -server -Djava.net.preferIPv4Stack=true -Xmx128m -Xms64m -ea -cp "$CP" lcm.spy.Spy --lcm-url="$LCM_URL"
