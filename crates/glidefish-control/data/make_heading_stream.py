#!/usr/bin/env python3
"""Writes heading_stream.csv: a SYNTHESISED sensor stream for the firmware-loop example.

It is not a recording of Grace. The motion is prescribed (not simulated): a 10 Hz stream
(§7.4's sample rate) of 60 s in which the yaw decays from 30° as a damped oscillation, the
pitch stays near −30° and the roll wobbles by ±2°. The gyro rates are the body rates of
that motion by the inverse of the ZYX kinematics (so (7.4) recovers ψ̇ from them), the depth
grows at the glide's sink rate, and every sensor gets white noise and quantisation of the
size of a small IMU's (compass 0.1° steps, σ 0.3°; gyro σ 0.005 rad/s; depth σ 5 mm).
Deterministic (seed 7). Run: python3 make_heading_stream.py > heading_stream.csv
"""
import math
import random

rng = random.Random(7)
rate, seconds = 10.0, 60.0
n = int(rate * seconds)
print("# SYNTHESISED sensor stream (not a recording): written by make_heading_stream.py in this folder;")
print("# prescribed motion (yaw decaying from 30 deg, pitch near -30 deg, roll +-2 deg) at 10 Hz with noise and quantisation.")
print("# columns: time s; roll, pitch, yaw rad (ZYX, compass/IMU); body rates w1, w2, w3 rad/s (gyro); depth m; body velocity v1, v2, v3 m/s")
print("t,phi,theta,psi,w1,w2,w3,depth,v1,v2,v3")


def motion(t):
    psi = math.radians(30.0) * math.exp(-t / 6.0) * math.cos(0.9 * t)
    dpsi = math.radians(30.0) * math.exp(-t / 6.0) * (-math.cos(0.9 * t) / 6.0 - 0.9 * math.sin(0.9 * t))
    phi = math.radians(2.0) * math.sin(0.5 * t)
    dphi = math.radians(2.0) * 0.5 * math.cos(0.5 * t)
    theta = math.radians(-30.0 + 1.0 * math.sin(0.3 * t))
    dtheta = math.radians(1.0) * 0.3 * math.cos(0.3 * t)
    return phi, theta, psi, dphi, dtheta, dpsi


def quant(x, step):
    return round(x / step) * step


for k in range(n):
    t = k / rate
    phi, theta, psi, dphi, dtheta, dpsi = motion(t)
    # inverse of the ZYX Euler kinematics (the inverse of (7.4) and its roll/pitch rows)
    w1 = dphi - dpsi * math.sin(theta)
    w2 = dtheta * math.cos(phi) + dpsi * math.cos(theta) * math.sin(phi)
    w3 = -dtheta * math.sin(phi) + dpsi * math.cos(theta) * math.cos(phi)
    deg = math.radians(0.1)
    att = [quant(a + rng.gauss(0.0, math.radians(0.3)), deg) for a in (phi, theta, psi)]
    gyro = [w + rng.gauss(0.0, 0.005) for w in (w1, w2, w3)]
    depth = 0.5 + 0.27 * math.sin(math.radians(30.0)) * t + rng.gauss(0.0, 0.005)
    vel = [0.27 + rng.gauss(0.0, 0.005), rng.gauss(0.0, 0.005), 0.02 + rng.gauss(0.0, 0.005)]
    print(",".join(f"{v:.6f}" if i == 0 else f"{v:.9f}" for i, v in enumerate([t] + att + gyro + [depth] + vel)))
