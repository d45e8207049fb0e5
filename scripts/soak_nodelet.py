#!/usr/bin/python3
"""Nodelet soak judge (docs/RELIABILITY.md): plays the bundled bag in a loop through a running
tracker nodelet (tracker.launch, compressed), frame by frame (each frame waits for its track, so
every frame is tracked), re-initialising at the first ground-truth box of every loop, with the
stamps moved on every loop so that they keep increasing. Samples the nodelet manager's resident
memory (VmRSS of its process) every --sample-every frames and records each frame's latency
(publishing -> receiving its track) and node time (TrackedObject.processing_ms).

Passes when the RSS at the end is within --max-growth percent of the RSS after --warmup frames
and the median latency of the last third is within --max-latency-change percent of the first
third's. Writes OUT/samples.csv (frame, rss_kb, latency_ms, node_ms: medians over the frames since
the previous sample) and OUT/report.txt; exit status 0 on pass, 1 on fail.

    soak_nodelet.py --bag test/data/bags/bird2.bag --frames 20000 --out out/soak_nodelet
(scripts/soak_nodelet.sh starts the master and the tracker and runs this.)
"""
import argparse
import os
import statistics
import sys
import time
import xmlrpc.client

import rosgraph
import rospy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bag_player  # noqa: E402


def manager_pid(name):
    """Process id of a ROS node, asked through its own XML-RPC API."""
    uri = rosgraph.Master("/soak").lookupNode(name)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/soak")
    if code != 1:
        raise RuntimeError("node %s did not give its pid" % name)
    return int(pid)


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS for pid %d" % pid)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--bag", required=True)
    ap.add_argument("--frames", type=int, default=20000)
    ap.add_argument("--warmup", type=int, default=2000)
    ap.add_argument("--sample-every", type=int, default=100)
    ap.add_argument("--max-growth", type=float, default=2.0, help="percent")
    ap.add_argument("--max-latency-change", type=float, default=25.0, help="percent")
    ap.add_argument("--manager", default="/sht_tracker_manager")
    ap.add_argument("--out", default="out/soak_nodelet")
    args = ap.parse_args(rospy.myargv()[1:])
    if args.warmup >= args.frames:
        print("soak: --warmup %d must be below --frames %d" % (args.warmup, args.frames))
        return 2
    os.makedirs(args.out, exist_ok=True)

    rospy.init_node("soak_nodelet")
    frames, truth = bag_player.load_bag(args.bag, "/camera/image_raw")
    player = bag_player.FramePlayer("compressed")
    if not player.wait_for_tracker(60.0):
        print("soak: the tracker did not connect")
        return 1
    pid = manager_pid(args.manager)

    samples = []  # (frame, rss_kb, median latency ms, median node ms since the last sample)
    latencies, node_ms = [], []  # per frame
    rss_start = rss_kb(pid)
    started = time.time()
    done = 0
    loop = 0
    results = []
    while done < args.frames and not rospy.is_shutdown():
        count = min(len(frames), args.frames - done)
        # Every loop on stamps after the previous one's: no stamp meets an earlier one.
        loop_frames, loop_truth = bag_player.shifted(frames[:count], truth,
                                                      loop * len(frames) * 0.1)
        player.forget()

        def on_frame(i, msg):
            # Wait mode: the answer just received is this frame's first.
            latencies.append(1e3 * player.latencies[-1])
            node_ms.append(msg.processing_ms)
            n = done + i + 1
            if n % args.sample_every == 0:
                samples.append((n, rss_kb(pid), statistics.median(latencies[-args.sample_every:]),
                                statistics.median(node_ms[-args.sample_every:])))

        results = bag_player.play_sequence(player, loop_frames, loop_truth, init_frame=0,
                                           wait=True, timeout=60.0, on_frame=on_frame)
        done += count
        loop += 1
        if loop % 20 == 0:
            print("soak: %d frames, rss %d kB, %.0f s" % (done, rss_kb(pid), time.time() -
                                                           started), flush=True)
    elapsed = time.time() - started
    rss_end = rss_kb(pid)
    after_warmup = next((s[1] for s in samples if s[0] >= args.warmup), rss_start)
    growth = 100.0 * (rss_end - after_warmup) / after_warmup
    third = len(latencies) // 3
    lat_thirds = [statistics.median(latencies[k * third:(k + 1) * third]) for k in range(3)]
    node_thirds = [statistics.median(node_ms[k * third:(k + 1) * third]) for k in range(3)]
    change = 100.0 * (lat_thirds[2] - lat_thirds[0]) / lat_thirds[0]
    ok = (done == args.frames and growth < args.max_growth and
          abs(change) <= args.max_latency_change)

    with open(os.path.join(args.out, "samples.csv"), "w") as f:
        f.write("frame,rss_kb,latency_ms,node_ms\n")
        for s in samples:
            f.write("%d,%d,%.3f,%.3f\n" % s)
    report = [
        "frames=%d loops=%d elapsed_s=%.0f manager_pid=%d" % (done, loop, elapsed, pid),
        "rss_kb: start=%d after_warmup(%d frames)=%d end=%d peak_sampled=%d growth=%.2f%% "
        "(limit %.1f%%)" % (rss_start, args.warmup, after_warmup, rss_end,
                            max(s[1] for s in samples), growth, args.max_growth),
        "latency_ms median per third: %.2f / %.2f / %.2f (change %.1f%%, limit %.0f%%)" %
        (lat_thirds[0], lat_thirds[1], lat_thirds[2], change, args.max_latency_change),
        "node_ms median per third: %.2f / %.2f / %.2f" % tuple(node_thirds),
        "dropped=%d rejected=%d" % (results[-1].frames_dropped, results[-1].frames_rejected),
        "soak: %s" % ("PASS" if ok else "FAIL"),
    ]
    with open(os.path.join(args.out, "report.txt"), "w") as f:
        f.write("\n".join(report) + "\n")
    print("\n".join(report))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
