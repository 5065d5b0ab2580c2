# Sistema 1 of the assignment: three equal blocks in a chain between two walls.
#
#   |--k--[m]--2k--[m]--k--[m]--k--|
#          x1        x2       x3
#
# Frictionless horizontal surface, free vibration (no damping, no applied force).
name: sistema_1
title:
  es: "Sistema 1: cadena de tres masas"
  en: "System 1: three-mass chain"
description:
  es: >-
    Tres bloques de masa m deslizan sin fricción sobre una superficie horizontal, unidos entre sí
    y a dos paredes fijas por resortes k, 2k, k y k. Las coordenadas x1, x2 y x3 son los
    desplazamientos de los bloques hacia la derecha, medidos desde el equilibrio.
  en: >-
    Three blocks of mass m slide without friction on a horizontal surface, tied to each other and
    to two fixed walls by springs k, 2k, k and k. The coordinates x1, x2 and x3 are the blocks'
    displacements to the right, measured from equilibrium.
parameters:
  m: {latex: m, es: masa de cada bloque, en: mass of each block}
  k: {latex: k, es: rigidez de referencia, en: reference stiffness}
  g: {latex: g, es: aceleración de la gravedad, en: acceleration of gravity}
coordinates:
  x1: {latex: x_1, es: desplazamiento del bloque 1, en: displacement of block 1}
  x2: {latex: x_2, es: desplazamiento del bloque 2, en: displacement of block 2}
  x3: {latex: x_3, es: desplazamiento del bloque 3, en: displacement of block 3}
gravity: g
bodies:
  b1: {mass: m, block: {coordinate: x1, at: [2, 0]}, es: bloque 1, en: block 1}
  b2: {mass: m, block: {coordinate: x2, at: [4.5, 0]}, es: bloque 2, en: block 2}
  b3: {mass: m, block: {coordinate: x3, at: [7, 0]}, es: bloque 3, en: block 3}
points:
  A: {at: [0, 0]}
  B: {at: [9, 0]}
springs:
  k1: {between: [A, b1], stiffness: k}
  k2: {between: [b1, b2], stiffness: 2*k}
  k3: {between: [b2, b3], stiffness: k}
  k4: {between: [b3, B], stiffness: k}

# The numbers of the results page (src/mdof/analysis.py): SI units.
analysis:
  values:
    m: {value: 2, unit: kg}
    k: {value: 800, unit: N/m}
    g: {value: 9.81, unit: m/s^2}
  initial: {x1: 0.01}          # released from rest
  forcing:
    harmonic: {coordinate: x1, amplitude: 1}   # N, over the default band
  duration: 1.5                 # s
