# The detection study of the fault library (docs/sweep.md): every fault kind, from 60 s of a
# 120 s run, on synthetic labelled runs made by the raycast model (the reality the minimal
# predictor has not seen), each of 12 runs from starts spread over the arena, at periods 5 and
# 10 s. 12 x 8 x 2 = 192 jobs, about two minutes on 2 cores. Its tables and figure are in
# bench/results/fault_study/ with the commands that made them (README there).
sweep: fault_study
axes:
  fidelity: [minimal]
  samples: [100]
  period_s: [5, 10]
  run:
    - synthetic: {count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: left=0.85@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: right=0.7@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: left=stuck@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: bias=left:50@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: ir2=dead@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: ir1=stuck@60, count: 12, start_disc_radius_m: 0.25}
    - synthetic: {fault: ir5=noisy:150@60, count: 12, start_disc_radius_m: 0.25}
