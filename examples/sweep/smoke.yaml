# A small sweep (16 jobs, well under a minute on 2 cores): the detector at two periods and two
# seeds over the sample's recorded faulty run and three synthetic runs made by the raycast model
# (two with the recorded fault from 60 s, one healthy). The README runs it on GNU parallel and
# Slurm; docs/sweep.md describes every key.
sweep: smoke
task: detect
axes:
  fidelity: [minimal]
  samples: [20]
  period_s: [5, 10]
  seed: [1, 2]
  run:
    - file: ../../data/sample/long/fault_at_60s_a.tracking.csv
      fault_onset_s: 60
      fault: left=0.85@60
    - synthetic: {fault: left=0.85@60, duration_s: 120, count: 2}
    - synthetic: {duration_s: 120, count: 1}
