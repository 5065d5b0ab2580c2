# Sistema 2 of the assignment: a pinned slender rod driving two blocks.
#
#        O  (pin)
#        |\
#        | \  θ           rod: uniform, mass m, length L
#   L/3  |
#        |
#   L/3  P ---k--- [m] ---2k--- [2m]
#        |          x1           x2
#        |
#
# P lies 2L/3 below O. Blocks slide without friction; gravity acts on the rod.
# θ is positive when P moves in +x, the direction of x1 and x2.
# Another reading of the figure (spring at L/3) is the one edit `along: L/3` below.
name: sistema_2
title:
  es: "Sistema 2: barra esbelta articulada con dos bloques"
  en: "System 2: pinned slender rod with two blocks"
description:
  es: >-
    Una barra esbelta uniforme de masa m y longitud L cuelga de un pasador sin fricción O en su
    extremo superior; θ es su giro desde la vertical. El punto P de la barra, a 2L/3 por debajo
    de O, está unido por un resorte horizontal k a un bloque de masa m (desplazamiento x1), y
    éste por un resorte 2k a un bloque de masa 2m (desplazamiento x2). Los bloques deslizan sin
    fricción; la gravedad actúa sobre la barra. θ es positivo cuando P se mueve en el sentido de
    x1 y x2.
  en: >-
    A uniform slender rod of mass m and length L hangs from a frictionless pin O at its upper
    end; θ is its rotation from the vertical. Point P of the rod, 2L/3 below O, is tied by a
    horizontal spring k to a block of mass m (displacement x1), and that block by a spring 2k to a
    block of mass 2m (displacement x2). The blocks slide without friction; gravity acts on the
    rod. θ is positive when P moves in the direction of x1 and x2.
parameters:
  m: {latex: m, es: masa de la barra y del bloque 1, en: mass of the rod and of block 1}
  k: {latex: k, es: rigidez de referencia, en: reference stiffness}
  L: {latex: L, es: longitud de la barra, en: length of the rod}
  g: {latex: g, es: aceleración de la gravedad, en: acceleration of gravity}
coordinates:
  theta: {latex: \theta, es: giro de la barra, en: rotation of the rod}
  x1: {latex: x_1, es: desplazamiento del bloque 1, en: displacement of block 1}
  x2: {latex: x_2, es: desplazamiento del bloque 2, en: displacement of block 2}
gravity: g
bodies:
  rod: {mass: m, rod: {length: L, pin: O, angle: theta}, es: barra, en: rod}
  b1: {mass: m, block: {coordinate: x1, at: [L, -2*L/3]}, es: bloque 1, en: block 1}
  b2: {mass: 2*m, block: {coordinate: x2, at: [2*L, -2*L/3]}, es: bloque 2, en: block 2}
points:
  O: {at: [0, 0]}
  P: {body: rod, along: 2*L/3}
springs:
  k1: {between: [P, b1], stiffness: k}
  k2: {between: [b1, b2], stiffness: 2*k}
drawing:
  values: {L: 3}

# The numbers of the results page (src/mdof/analysis.py): SI units.
analysis:
  values:
    m: {value: 2, unit: kg}
    k: {value: 500, unit: N/m}
    L: {value: 1.2, unit: m}
    g: {value: 9.81, unit: m/s^2}
  initial: {theta: 0.05}          # released from rest
  forcing:
    harmonic: {coordinate: x2, amplitude: 1}   # N, over the default band
  duration: 4                 # s
