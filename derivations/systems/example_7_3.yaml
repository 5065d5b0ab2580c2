# Examples 7.3 (free-body diagrams) and 7.6 (Lagrange): a cart carrying a double pendulum.
#
#   |--k--[ cart m ]--> x         frictionless floor
#             A o
#               \  θ1             bar AB: uniform, mass m, length L
#                o B
#                 \  θ2           bar BC: uniform, mass m, length L
#                  C
name: example_7_3
title:
  es: "Ejemplos 7.3 y 7.6: carro con péndulo doble"
  en: "Examples 7.3 and 7.6: cart carrying a double pendulum"
description:
  es: >-
    Un carro de masa m rueda sin fricción y está unido a una pared por un resorte k. Del carro
    cuelga, articulado en A, un péndulo doble formado por dos barras esbeltas uniformes AB y BC,
    cada una de masa m y longitud L, articuladas entre sí en B. Las coordenadas son el
    desplazamiento x del carro y los giros θ1 y θ2 de las barras desde la vertical.
  en: >-
    A cart of mass m rolls without friction and is tied to a wall by a spring k. A double
    pendulum hangs from the cart, pinned at A: two uniform slender bars AB and BC, each of mass m
    and length L, pinned to each other at B. The coordinates are the cart's displacement x and
    the bars' rotations θ1 and θ2 from the vertical.
parameters:
  m: {latex: m, es: masa del carro y de cada barra, en: mass of the cart and of each bar}
  k: {latex: k, es: rigidez del resorte, en: spring stiffness}
  L: {latex: L, es: longitud de cada barra, en: length of each bar}
  g: {latex: g, es: aceleración de la gravedad, en: acceleration of gravity}
coordinates:
  x: {latex: x, es: desplazamiento del carro, en: displacement of the cart}
  theta1: {latex: \theta_1, es: giro de la barra AB, en: rotation of bar AB}
  theta2: {latex: \theta_2, es: giro de la barra BC, en: rotation of bar BC}
gravity: g
bodies:
  cart: {mass: m, block: {coordinate: x, at: [0, 0], width: 1.6, surface: N}, es: carro, en: cart}
  bar1: {mass: m, rod: {length: L, pin: A, angle: theta1}, es: barra AB, en: bar AB}
  bar2: {mass: m, rod: {length: L, pin: B, angle: theta2}, es: barra BC, en: bar BC}
points:
  W: {at: [-3, 0]}
  A: {body: cart, at: [0, 0]}
  B: {body: bar1, along: L}
  C: {body: bar2, along: L}        # the free end of bar BC, as the chapter's figure names it
springs:
  k1: {between: [W, cart], stiffness: k}
drawing:
  values: {L: 2}
