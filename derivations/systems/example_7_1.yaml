# Examples 7.1 (free-body diagrams) and 7.4 (Lagrange) of the reference chapter.
#
#   |--k--[m]--2k--[2m]--k--[m]--3k--|
#          x1        x2        x3 --> F(t)
name: example_7_1
title:
  es: "Ejemplos 7.1 y 7.4: tres bloques con una fuerza F(t)"
  en: "Examples 7.1 and 7.4: three blocks driven by a force F(t)"
description:
  es: >-
    Tres bloques de masas m, 2m y m deslizan sin fricción sobre una superficie horizontal,
    unidos entre sí y a dos paredes por resortes k, 2k, k y 3k. Una fuerza F(t) actúa sobre el
    tercer bloque.
  en: >-
    Three blocks of masses m, 2m and m slide without friction on a horizontal surface, tied to each
    other and to two walls by springs k, 2k, k and 3k. A force F(t) acts on the third block.
parameters:
  m: {latex: m, es: masa de referencia, en: reference mass}
  k: {latex: k, es: rigidez de referencia, en: reference stiffness}
  g: {latex: g, es: aceleración de la gravedad, en: acceleration of gravity}
coordinates:
  x1: {latex: x_1, es: desplazamiento del bloque 1, en: displacement of block 1}
  x2: {latex: x_2, es: desplazamiento del bloque 2, en: displacement of block 2}
  x3: {latex: x_3, es: desplazamiento del bloque 3, en: displacement of block 3}
inputs:
  F: {latex: F, es: fuerza aplicada al bloque 3, en: force applied to block 3}
gravity: g
bodies:
  b1: {mass: m, block: {coordinate: x1, at: [2, 0]}, es: bloque 1, en: block 1}
  b2: {mass: 2*m, block: {coordinate: x2, at: [4.5, 0]}, es: bloque 2, en: block 2}
  b3: {mass: m, block: {coordinate: x3, at: [7, 0]}, es: bloque 3, en: block 3}
points:
  A: {at: [0, 0]}
  B: {at: [9, 0]}
springs:
  k1: {between: [A, b1], stiffness: k}
  k2: {between: [b1, b2], stiffness: 2*k}
  k3: {between: [b2, b3], stiffness: k}
  k4: {between: [b3, B], stiffness: 3*k}
forces:
  F: {point: b3, magnitude: F(t), direction: [1, 0], latex: F(t)}
