#!/usr/bin/env python3
"""Where the supervisor's clock thread loses time: an ftrace of one helirig run.

Usage (root; Python 3 standard library only):

    python3 tools/rt_wakeups.py -- target/release/helirig run --duration 20 --quiet --no-keys

It records the kernel's sched_waking, sched_switch, hrtimer_start and hrtimer_expire_entry
events while the command runs (tracefs is mounted on a temporary directory if it is not
mounted), then prints, for the command's own process (the supervisor, whose main thread is the clock
thread) and for the nodes' real-time threads:

- timer lateness: hrtimer expiry time minus the time the sleep asked for (the interrupt
  arrived late: the hypervisor or an interrupts-off section);
- wake -> run, for wake-ups at real-time priority (the tick loop): from sched_waking to the
  sched_switch onto the thread (the CPU was busy: a
  higher priority, or a kernel that cannot preempt the running task yet), with the task that
  held the CPU and its state;
- how the thread left the CPU while SCHED_FIFO (S: sleeping, R: preempted, D: blocked in I/O).

This is how README "Real-time scheduling" attributes the milliseconds on the development VM.
"""

import os
import re
import subprocess
import sys
import tempfile
import time

EVENTS = ["sched:sched_waking", "sched:sched_switch",
          "timer:hrtimer_start", "timer:hrtimer_expire_entry"]
LINE = re.compile(r"^\s*(.+?)-(\d+)\s+\[(\d+)\]\s+\S+\s+([\d.]+): (\w+): (.*)$")


def field(text, name):
    m = re.search(name + r"=(\S+)", text)
    return m.group(1) if m else None


def tracefs():
    for d in ("/sys/kernel/tracing", "/sys/kernel/debug/tracing"):
        if os.path.exists(os.path.join(d, "trace_pipe")):
            return d, None
    d = tempfile.mkdtemp(prefix="helirig-tracefs-")
    subprocess.run(["mount", "-t", "tracefs", "nodev", d], check=True)
    return d, d


def write(d, name, value):
    with open(os.path.join(d, name), "w") as f:
        f.write(value)


def record(cmd, out_path):
    d, mounted = tracefs()
    write(d, "tracing_on", "0")
    write(d, "set_event", "\n".join(EVENTS) + "\n")
    write(d, "trace", "")
    # `cat` copies the pipe with far less CPU than Python would (the copy competes with the run).
    with open(out_path, "w") as out:
        reader = subprocess.Popen(["cat", os.path.join(d, "trace_pipe")], stdout=out)
        write(d, "tracing_on", "1")
        proc = subprocess.Popen(cmd)
        code = proc.wait()
        write(d, "tracing_on", "0")
        write(d, "set_event", "")
        time.sleep(0.5)
        reader.terminate()
        reader.wait()
    if mounted:
        subprocess.run(["umount", mounted], check=False)
        os.rmdir(mounted)
    return proc.pid, code


def percentile(values, p):
    v = sorted(values)
    return v[max(0, int(p * len(v)) - 1)] if v else float("nan")


def analyze(path, pid):
    pid = str(pid)
    asked = {}          # hrtimer pointer -> softexpires (ns, CLOCK_MONOTONIC)
    timer_late = []     # the clock thread's sleeps: us late
    fired = None        # (lateness us, trace time) of the last expiry of the clock's timer
    woken = {}          # pid -> trace time of its real-time wake-up
    wake_run = {"clock": [], "nodes": []}  # (us, cpu, the task that held the CPU, its state)
    leaves = {}
    for line in open(path, errors="replace"):
        m = LINE.match(line)
        if not m:
            continue
        _, tpid, cpu, t, name, rest = m.groups()
        t = float(t)
        if name == "hrtimer_start" and tpid == pid and "hrtimer_wakeup" in rest:
            asked[field(rest, "hrtimer")] = int(field(rest, "softexpires"))
        elif name == "hrtimer_expire_entry" and "hrtimer_wakeup" in rest:
            ptr = field(rest, "hrtimer")
            if ptr in asked:
                fired = ((int(field(rest, "now")) - asked.pop(ptr)) / 1e3, t)
        elif name == "sched_waking":
            # Only wake-ups at real-time priority (kernel prio < 100) of helirig threads: the
            # clock thread (the command's pid) and the nodes.
            if int(field(rest, "prio")) >= 100 or field(rest, "comm") != "helirig":
                continue
            who = field(rest, "pid")
            woken[who] = t
            if who == pid:
                if fired and abs(fired[1] - t) < 1e-4:
                    timer_late.append(fired[0])
                fired = None
        elif name == "sched_switch":
            nxt = field(rest, "next_pid")
            if nxt in woken:
                holder = re.search(r"prev_comm=(.*?) prev_pid", rest).group(1)
                group = "clock" if nxt == pid else "nodes"
                us = (t - woken.pop(nxt)) * 1e6
                wake_run[group].append((us, cpu, holder, field(rest, "prev_state"), t))
            if field(rest, "prev_pid") == pid and int(field(rest, "prev_prio")) < 100:
                state = field(rest, "prev_state")
                leaves[state] = leaves.get(state, 0) + 1
    print(f"clock timer lateness: {len(timer_late)} sleeps, p50 {percentile(timer_late, .5):.1f} "
          f"p99 {percentile(timer_late, .99):.1f} max {max(timer_late, default=0):.1f} us")
    worst = {g: sorted(runs, reverse=True)[:6] for g, runs in wake_run.items()}
    ticks = ticks_during(path, [w for ws in worst.values() for w in ws])
    for group, runs in wake_run.items():
        lat = [w[0] for w in runs]
        print(f"{group} wake -> run: {len(lat)} wake-ups, p50 {percentile(lat, .5):.1f} "
              f"p99 {percentile(lat, .99):.1f} max {max(lat, default=0):.1f} us; worst "
              "(us, cpu, the task that held the CPU, its state, scheduler ticks that CPU took "
              "meanwhile):")
        for w in worst[group]:
            us, cpu, holder, state, _ = w
            print(f"  {us:9.0f}  cpu {cpu}  {holder} ({state})  ticks {ticks[w]}")
    print("(a CPU that took its scheduler ticks (every 4 ms at HZ=250) while the woken thread "
          "waited was running the holder's kernel code: no preemption point; no ticks: the "
          "CPU itself was not running (hypervisor) or had interrupts off)")
    print(f"the clock thread left the CPU while real-time: {leaves} "
          "(S sleep, R preempted, D blocked)")


def ticks_during(path, waits):
    """For each wait (us, cpu, holder, state, end time): the scheduler ticks its CPU took."""
    counts = {w: 0 for w in waits}
    for line in open(path, errors="replace"):
        if "tick_nohz_handler" not in line or "hrtimer_expire_entry" not in line:
            continue
        m = LINE.match(line)
        if not m:
            continue
        cpu, t = m.group(3), float(m.group(4))
        for w in waits:
            if w[1] == cpu and w[4] - w[0] / 1e6 <= t <= w[4]:
                counts[w] += 1
    return counts


def main():
    if "--" not in sys.argv:
        sys.exit(__doc__)
    cmd = sys.argv[sys.argv.index("--") + 1:]
    fd, path = tempfile.mkstemp(prefix="helirig-trace-", suffix=".txt")
    os.close(fd)
    try:
        pid, code = record(cmd, path)
        print(f"command exited with {code}; trace {os.path.getsize(path) >> 20} MiB")
        analyze(path, pid)
    finally:
        os.remove(path)


if __name__ == "__main__":
    main()
