#!/usr/bin/env python3
"""Random small cases for the differential test of the `at` timing.

    make_case(rng, index) -> dict      (the parsed form of a case file)
    python3 cases.py --seed S --count N --out DIR

writes DIR/case_0000.yaml ...; case i of seed S is the same whatever the
count (each case has a generator of its own, case_rng(S, i)).
"""

import argparse
import os
import random

SOURCES = ("cache", "host", "peer")


def case_rng(seed, index):
    return random.Random("des-case:%d:%d" % (seed, index))


def _real(rng, lo, hi, digits=4):
    """A real in [lo, hi], rounded so that its text is short and exact to read back."""
    return round(rng.uniform(lo, hi), digits)


def _text(x):
    """A number as config text: ints plainly, reals by repr (round-trips exactly)."""
    if isinstance(x, int):
        return str(x)
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _spread(rng, subs, P):
    """Subsamples a sample processor, summing to subs: skewed, random or even."""
    style = rng.random()
    if style < 0.35:  # all on one processor
        L = [0] * P
        L[rng.randrange(P)] = subs
        return L
    if style < 0.55:  # one processor takes most
        L = [0] * P
        big = rng.randrange(P)
        L[big] = subs - rng.randint(0, subs // 8)
        rest = subs - L[big]
        for _ in range(rest):
            L[rng.randrange(P)] += 1
        return L
    if style < 0.85 and P > 1:  # random cuts
        cuts = sorted(rng.randint(0, subs) for _ in range(P - 1))
        edges = [0] + cuts + [subs]
        return [edges[i + 1] - edges[i] for i in range(P)]
    # the even spread, written out
    return [subs // P + (1 if p < subs % P else 0) for p in range(P)]


def _subsamples(rng, T):
    x = rng.random()
    if x < 0.08:
        return 0
    if x < 0.16:
        return 4096
    if x < 0.3:
        return rng.randint(0, 4 * T)
    return rng.randint(0, 4096)


def make_case(rng, index):
    """A random small case (index only names it; the draw is rng's).

    About 15% are saturated (a slow ring, depth 2, at least 3 nodes, mostly
    peer forwards) and 15% cold (every delivery host or peer)."""
    flavour = rng.random()
    saturated = flavour < 0.15
    cold = 0.15 <= flavour < 0.3

    N = rng.randint(3, 6) if saturated else rng.randint(1, 6)
    P = rng.choice((1, 2, 4))
    size = rng.choice((8, 16))
    T = size * size

    if saturated:
        ring_bw = rng.randint(200_000_000, 300_000_000)
        depth = 2
        agp_bw = rng.randint(1_000_000_000, 2_000_000_000)
        agp_lat = rng.randint(0, 200_000)
        cache_bw = rng.randint(400_000_000, 800_000_000)
    else:
        ring_bw = rng.randint(200_000_000, 4_000_000_000)
        depth = rng.randint(2, 4)
        agp_bw = rng.randint(50_000_000, 2_000_000_000)
        agp_lat = rng.randint(0, 2_000_000)
        cache_bw = rng.randint(20_000_000, 800_000_000)
    share = rng.choice((0, 0.5, _real(rng, 0, 0.75)))
    clear = rng.choice((0, 1, _real(rng, 0, 2)))
    steal = rng.choice((0, 1, _real(rng, 0, 2)))
    recon = rng.choice((1, _real(rng, 0.5, 4)))

    config = {
        "nodes": N,
        "ring.bandwidth": "%d B/s" % ring_bw,
        "ring.hop_latency": "%d ps" % rng.randint(0, 50_000),
        "ring.buffer_depth": depth,
        "agp.bandwidth": "%d B/s" % agp_bw,
        "agp.latency": "%d ps" % agp_lat,
        "tile_cache.bandwidth": "%d B/s" % cache_bw,
        "tile_cache.chips": rng.choice((1, 2)),
        "tile_cache.instruction_share": _text(share),
        "tile_cache.warp_reads": rng.choice(("true", "false")),
        "tile.size": size,
        "tile.sample_bytes": "8 B",
        "tile.apron": rng.choice((0, 0, 1)),
        # The config takes regions a whole number of tiles wide and high.
        "region.width": size * rng.randint(max(1, 16 // size), 128 // size),
        "region.height": size * rng.randint(max(1, 16 // size), 128 // size),
        "warp_array.clock": "%d Hz" % rng.randint(100_000_000, 600_000_000),
        "warp_array.warp_cycles": rng.randint(100, 3000),
        "warp_array.output_cycles": rng.randint(1, 512),
        "region_accumulator.sample_processors": P,
        "region_accumulator.subsample_cycles": rng.randint(1, 8),
        "region_accumulator.queue_depth": rng.choice((0, rng.randint(0, 16), rng.randint(0, 256))),
        "region_accumulator.clear_cycles_per_pixel": _text(clear),
        "reconstruction.cycles_per_pixel": _text(recon),
        "reconstruction.steal_cycles_per_pixel": _text(steal),
        "frame_buffer.pixel_bytes": "4 B",
        "host.bin_header_bytes": "%d B" % rng.choice((16, 0, rng.randint(0, 64))),
        "host.bin_entry_bytes": "%s B" % rng.choice(("8", "4", _text(_real(rng, 1, 16, 2)))),
        "host.forward_request_bytes": "%d B" % rng.choice((16, rng.randint(1, 64))),
    }
    config = {k: (v if isinstance(v, str) else _text(v)) for k, v in config.items()}

    if saturated:
        weights = (0.1, 0.2, 0.7)  # cache, host, peer
    elif cold:
        weights = (0.0, 0.5, 0.5) if N >= 2 else (0.0, 1.0, 0.0)
    else:
        weights = rng.choice(((0.6, 0.25, 0.15), (0.34, 0.33, 0.33), (0.1, 0.6, 0.3), (1.0, 0.0, 0.0)))
    if N < 2:
        weights = (weights[0], weights[1] + weights[2], 0.0)
        if weights == (0.0, 0.0, 0.0):
            weights = (0.0, 1.0, 0.0)
    spread_p = rng.choice((0.0, 0.3, 0.7))
    quadrant_p = rng.choice((0.0, 0.15, 0.4))
    pool = rng.randint(2, 40)  # tile ids drawn from 0 .. pool-1: repeats within and across nodes

    frames = []
    for f in range(rng.randint(1, 3)):
        region_id = 0
        nodes = []
        for n in range(N):
            regions = []
            rendered = []
            for _ in range(rng.randint(1, 4) if saturated else rng.randint(0, 4)):
                tiles = []
                for _ in range(rng.randint(1, 8)):
                    tile = rng.randrange(pool)
                    subs = _subsamples(rng, T)
                    if rng.random() < spread_p:
                        tiles.append([tile, subs, _spread(rng, subs, P)])
                    else:
                        tiles.append([tile, subs])
                    if tile not in rendered:
                        rendered.append(tile)
                quadrant = -1 if rng.random() >= quadrant_p else rng.randint(0, 3)
                regions.append({"region": region_id, "quadrant": quadrant, "tiles": tiles})
                region_id += 1
            if rng.random() < 0.3:
                rng.shuffle(rendered)
            deliveries = []
            for tile in rendered:
                source = rng.choices(SOURCES, weights)[0]
                if source == "peer":
                    other = rng.randrange(N - 1)
                    deliveries.append([tile, "peer", other if other < n else other + 1])
                else:
                    deliveries.append([tile, source, -1])
            nodes.append({"deliveries": deliveries, "regions": regions})
        frames.append({"frame": f, "nodes": nodes})
    return {"config": config, "frames": frames}


def dump_case(case, index=None):
    """The case as YAML text, in the layout of the format's description."""
    out = [] if index is None else ["# case %d" % index]
    out.append("config:")
    for k, v in case["config"].items():
        out.append('  %s: "%s"' % (k, v))
    out.append("frames:")
    for fr in case["frames"]:
        out.append("  - frame: %d" % fr["frame"])
        out.append("    nodes:")
        for node in fr["nodes"]:
            if node["deliveries"]:
                out.append("      - deliveries:")
                for t, s, frm in node["deliveries"]:
                    out.append("          - [%d, %s, %d]" % (t, s, frm))
            else:
                out.append("      - deliveries: []")
            if node["regions"]:
                out.append("        regions:")
                for rj in node["regions"]:
                    out.append("          - region: %d" % rj["region"])
                    out.append("            quadrant: %d" % rj["quadrant"])
                    out.append("            tiles:")
                    for t in rj["tiles"]:
                        if len(t) > 2:
                            out.append("              - [%d, %d, [%s]]" % (t[0], t[1], ", ".join(str(x) for x in t[2])))
                        else:
                            out.append("              - [%d, %d]" % (t[0], t[1]))
            else:
                out.append("        regions: []")
    return "\n".join(out) + "\n"


def write_case(path, case, index=None):
    with open(path, "w") as f:
        f.write(dump_case(case, index))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--count", type=int, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for i in range(a.count):
        write_case(os.path.join(a.out, "case_%04d.yaml" % i), make_case(case_rng(a.seed, i), i), i)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
