#!/usr/bin/env bash
# Issue 20, after the first analysis of R = 10-40 (eighteenth session): the
# peak of e_c moves down with R, so the large discs need the low side of the
# grid: 0.6, 0.7, 0.9, 1.1e8 erg x (R/20)^2 at R = 30 and 40 first (cheap,
# most information for the collapse), then R = 60 (the preset's window, in
# flight with checkpoints) and its low side 0.8, 1.0e8 x 9.
# study2d (nineteenth session): R = 60 brackets its expected peak first
# (0.8-1.4e8 x 9, 6 seeds), then the rest of the preset window.
cd /work/study
B=./brittle-ck
C="--checkpoint-every 5e-4 --lean --jobs 2"
S="--scale-energy-with-mass --reference-radius 20"
LOW=0.6e8,0.7e8,0.9e8,1.1e8
$B sweep --radii 30 --seeds 20 --energies $LOW $S $C --out /work/study/scaling2 >> scaling2.log 2>&1
$B sweep --radii 40 --seeds 10 --energies $LOW $S $C --out /work/study/scaling2 >> scaling2.log 2>&1
$B sweep --radii 60 --seeds 6 --energies 0.8e8,1.0e8,1.2e8,1.4e8 $S $C --out /work/study/scaling2 >> scaling2.log 2>&1
$B sweep --preset scaling --radii 60 $C --out /work/study/scaling2 >> scaling2.log 2>&1
echo done > scaling2d.done
