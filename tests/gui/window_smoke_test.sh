#!/usr/bin/env bash
# Real-window smoke test: the GUI under xvfb-run on a small session, a click sent with xdotool,
# the window saved with F12, then Ctrl+Q. Skips (exit 77) when xvfb-run or xdotool is missing,
# fails instead when MAPSTATION_REQUIRE_GUI=1 (CI: the GUI must have been tested for real).
# usage: window_smoke_test.sh MAPSTATION SESSION_MAKER_BINARY WORK_DIR
set -u
MAPSTATION="$1"; MAKER="$2"; WORK="$3"
for tool in xvfb-run xdotool; do
  if ! command -v "$tool" > /dev/null; then
    if [ "${MAPSTATION_REQUIRE_GUI:-0}" = 1 ]; then
      echo "FAIL: $tool is not installed (apt-get install xvfb xdotool) and MAPSTATION_REQUIRE_GUI=1 (CI) requires the real-window smoke test"
      exit 1
    fi
    echo "SKIP: $tool is not installed (apt-get install xvfb xdotool); the real-window smoke test did not run"
    exit 77
  fi
done
rm -rf "$WORK"; mkdir -p "$WORK"
"$MAKER" "$WORK/session" || { echo "FAIL: could not make the test session"; exit 1; }
# Under the sanitizer stage, the real-window GUI runs without LeakSanitizer: with a display, the Qt
# that VTK's Qt support (pulled in by libpcl_io) loads leaves 112 bytes whose stacks end in an
# unloaded module ("<unknown module>"), which no suppression can match, in about half the runs.
# MapStation's own GUI code is leak-checked by the headless GUI suites (gui_*_tests); ASan and
# UBSan still check this run.
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi
cat > "$WORK/drive.sh" <<'INNER'
#!/usr/bin/env bash
set -u
MAPSTATION="$1"; WORK="$2"
export MAPSTATION_CAPTURE="$WORK/window.png"
"$MAPSTATION" "$WORK/session" > "$WORK/gui.out" 2> "$WORK/gui.err" &
PID=$!
WIN=""
for i in $(seq 1 100); do
  WIN=$(xdotool search --name '^MapStation$' 2>/dev/null | head -1)
  [ -n "$WIN" ] && break
  kill -0 $PID 2>/dev/null || break
  sleep 0.2
done
if [ -z "$WIN" ]; then echo "FAIL: no MapStation window appeared"; cat "$WORK/gui.err"; kill $PID 2>/dev/null; exit 1; fi
sleep 2
# A click in the 3D view (right of the panel), then F12 saves the window, Ctrl+Q quits.
# No window manager runs under Xvfb: focus the window ourselves; then real (XTEST) input.
xdotool windowfocus "$WIN"
# ImGui 1.86 samples the mouse buttons once a frame, so the click is held for a while. Keys come
# from GLFW's key events (GuiApp::onKey), so quick taps must work: F12 and Ctrl+Q are tapped
# (pressed and released at once, well within one llvmpipe frame).
xdotool mousemove 1000 400 mousedown 1 sleep 0.4 mouseup 1
sleep 0.5
xdotool key F12
for i in $(seq 1 50); do [ -s "$WORK/window.png" ] && break; sleep 0.2; done
xdotool key ctrl+q
for i in $(seq 1 50); do kill -0 $PID 2>/dev/null || break; sleep 0.2; done
if kill -0 $PID 2>/dev/null; then echo "FAIL: the GUI did not quit on Ctrl+Q"; kill $PID; exit 1; fi
wait $PID; RC=$?
[ $RC -eq 0 ] || { echo "FAIL: the GUI exited with $RC"; cat "$WORK/gui.err"; exit 1; }
INNER
chmod +x "$WORK/drive.sh"
xvfb-run -a -s "-screen 0 1600x900x24" "$WORK/drive.sh" "$MAPSTATION" "$WORK" || exit 1
if [ ! -s "$WORK/window.png" ] || [ "$(head -c 4 "$WORK/window.png" | tail -c 3)" != "PNG" ]; then
  echo "FAIL: F12 wrote no PNG at $WORK/window.png"; exit 1
fi
echo "OK: window opened, click sent, F12 tapped: $WORK/window.png written, Ctrl+Q tapped: quit cleanly"
