# The WarpEngine as the paper describes it ("Sort-First Parallelism for Image-Based Rendering").
# Every key and its meaning: `warpengine-sim config list`, `warpengine-sim config explain KEY`.
nodes: 4                        # 4 nodes, the 6x4 VGA regions interleaved over them (3.2)

output:
  resolution: VGA               # 720x486 (3.1)
  fov: 70 deg
  intrinsics: fov               # or 'fx fy cx cy' in pixels: a real camera's calibration
  convention: opencv            # output.intrinsics' pixel centres at integers (pixel_corner: ours)
  rate: 30 Hz

tile:
  size: 16                      # 16x16 samples
  sample_bytes: 8 B             # colour and depth: 2 KB a tile (3.2)
  apron: 0                      # 1: a 17x17 tile with the samples it shares with its neighbours

region:
  width: 128                    # 128x128 pixels = 256x256 warpbuffer locations (3.1)
  height: 128

warpbuffer:
  supersampling: 2              # 2x2 (1.2)
  access_bytes: 10 B            # per subsample (1.2)

warp_array:
  clock: 300 MHz                # (3.3)
  warp_cycles: 2000             # about 2000 cycles to warp a tile...
  output_cycles: 256            # ...plus n x 256 to output n subsamples a sample
  subsamples: 8                 # n where it is predicted (8 to 16 measured, 1.2)

region_accumulator:
  sample_processors: 4          # (2.4)
  subsample_cycles: 4           # a processor resolves a subsample in 4 cycles: 4 keep up with the warp array
  queue_depth: 64               # subsamples a processor's input queue holds (at; not in the paper)
  clear_cycles_per_pixel: 0     # clearing a warpbuffer half after the swap (0: read-and-clear; at)

tile_cache:
  capacity: 256 Mbit            # one SDRAM chip: 16 Ktiles (3.2)
  chips: 1
  bandwidth: 266 MB/s           # 16 pins at 133 MHz
  instruction_share: 0.5        # half kept for warp-array instructions
  warp_reads: false             # as the paper: only arrivals and forwards use the port

agp:
  bandwidth: 533 MB/s           # AGP 2x; AGP 4x is 1066 MB/s (3.2)
  latency: 1 us

ring:
  bandwidth: 8 Gb/s             # 8 to 64 Gb/s attainable (3.2)
  hop_latency: 10 ns
  buffer_depth: 8               # messages a stop's transit buffer holds (at least 2; at)

reconstruction:
  method: forward               # forward rasterization with offsets (2.4) | splat
  cycles_per_pixel: 1
  steal_cycles_per_pixel: 1     # warpbuffer cycles each sample processor gives the reconstruction buffer a pixel (at)

frame_buffer:
  pixel_bytes: 4 B

sim:
  detail: image                 # image | counts | predicted
  trace: true                   # trace.vcd
  trace_level: regions          # regions | tiles (per-tile states and link busy: large)
  trace_format: vcd             # vcd | fst (converted by vcd2fst, from Debian's gtkwave package)
  frames: 0                     # 0: the whole path
  fidelity: lt                  # analytic | lt | at | auto
  auto_bound: 2                 # auto: the cheapest within 2 % of at's frame times
  quantum: 100 us                # lt: decoupling and bandwidth-charging window
  threads: 0                    # worker threads (ray casting, host, golden renderer), 0: one a core it may use

scene:
  name: town                    # the Eurotown analog (3)
  path: typ
  scale: 1                      # reference images at the output's sampling rate

host:
  mode: vfc                     # vfc | vfcts | oc (3)
  segments: 8                   # up to 8 depth segments a tile
  oc_divisor: 2                 # oc: one depth-buffer sample a 2x2-pixel block
  oc_coincidence: 0.05          # oc: within 5% of its depth a covered segment shows the same surface
  allocation: static            # regions interleaved over nodes (3.2); or greedy, quasi_static, split
  imbalance_bound: 1.2
  cache_policy: drop_unused     # a tile not used in a frame is dropped (3.2)
  bin_header_bytes: 16 B        # the command that starts a region job on its node (over AGP and the ring)
  bin_entry_bytes: 8 B          # and each tile it names
  forward_request_bytes: 16 B   # the host asking a node to forward a tile from its cache
