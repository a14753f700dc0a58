#!/usr/bin/env bash
# The operator window on a session in a real (X) window under Xvfb, saved by the GUI's own F12
# (MAPSTATION_CAPTURE): how screenshots/gui_demo_window.png is made.
#   usage: scripts/gui_window_screenshot.sh MAPSTATION SESSION OUT.png [SETTLE_SECONDS]
# SETTLE_SECONDS (default 60): how long the window runs before F12, for the display clouds to load
# (the demo garage's 600 scans take ~30 s on llvmpipe with 2 busy cores). Give it a copy of the
# session: the GUI may write its autosave beside session.json.
set -u
if [ $# -lt 3 ]; then echo "usage: $0 MAPSTATION SESSION OUT.png [SETTLE_SECONDS]" >&2; exit 2; fi
for tool in xvfb-run xdotool; do
  command -v "$tool" >/dev/null || { echo "$0: $tool is not installed (apt-get install xvfb xdotool)" >&2; exit 1; }
done
MAPSTATION=$(realpath "$1"); SESSION=$(realpath "$2"); OUT=$(realpath -m "$3"); SETTLE=${4:-60}
[ -f "$SESSION/session.json" ] || { echo "$0: $SESSION: no session.json (not a session folder)" >&2; exit 1; }
rm -f "$OUT"
WORK=$(mktemp -d)
cat > "$WORK/drive.sh" <<'INNER'
#!/usr/bin/env bash
set -u
MAPSTATION="$1"; SESSION="$2"; OUT="$3"; SETTLE="$4"; WORK="$5"
export MAPSTATION_CAPTURE="$OUT"
"$MAPSTATION" "$SESSION" > "$WORK/gui.out" 2> "$WORK/gui.err" &
PID=$!
WIN=""
for i in $(seq 1 150); do
  WIN=$(xdotool search --name '^MapStation' 2>/dev/null | head -1)
  [ -n "$WIN" ] && break
  kill -0 $PID 2>/dev/null || break
  sleep 0.2
done
if [ -z "$WIN" ]; then echo "no MapStation window appeared"; cat "$WORK/gui.err"; kill $PID 2>/dev/null; exit 1; fi
sleep "$SETTLE"
xdotool windowfocus "$WIN"   # no window manager under Xvfb
xdotool mousemove 1000 400
sleep 1
xdotool key F12
for i in $(seq 1 100); do [ -s "$OUT" ] && break; sleep 0.2; done
xdotool key ctrl+q
for i in $(seq 1 100); do kill -0 $PID 2>/dev/null || break; sleep 0.2; done
kill $PID 2>/dev/null
[ -s "$OUT" ] || { echo "F12 wrote no PNG"; cat "$WORK/gui.err"; exit 1; }
INNER
chmod +x "$WORK/drive.sh"
xvfb-run -a -s "-screen 0 1600x900x24" "$WORK/drive.sh" "$MAPSTATION" "$SESSION" "$OUT" "$SETTLE" "$WORK"
RC=$?
rm -rf "$WORK"
[ $RC -eq 0 ] && echo "wrote $OUT"
exit $RC
