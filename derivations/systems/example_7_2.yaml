# Examples 7.2 (free-body diagrams) and 7.5 (Lagrange): a vehicle body, its seat and
# passenger, driven through the suspension by the road.
#
#                 [m2]  x2 ^
#                   k3
#     ====B=========G=====C===A====   body m1, I; x1 up at G, θ counter-clockwise
#         |k2        <-c-> |   |k1
#       y2(t)            <-a-> y1(t)
#         <-b->
# A, B, C: where the front suspension, the rear one and the seat spring hold the body, at a, b
# and c from G (letters, which read the same in both languages' figures).
# Static spring forces balance the weights and are left out (coordinates from equilibrium).
name: example_7_2
title:
  es: "Ejemplos 7.2 y 7.5: carrocería, asiento y pasajero"
  en: "Examples 7.2 and 7.5: vehicle body, seat and passenger"
description:
  es: >-
    La carrocería es una barra rígida de masa m1 y momento de inercia centroidal I, con centro de
    masa G. La suspensión delantera (rigidez k1) está a una distancia a por delante de G y la
    trasera (k2) a una distancia b por detrás; las ruedas imponen los desplazamientos y1(t) e
    y2(t). El asiento con el pasajero (masa m2) descansa sobre un resorte k3 a una distancia c
    por delante de G. x1 es el desplazamiento vertical de G, θ el pequeño giro de la carrocería
    (positivo cuando el frente sube) y x2 el desplazamiento del asiento.
  en: >-
    The vehicle body is a rigid bar of mass m1 and centroidal moment of inertia I, with mass
    centre G. The front suspension (stiffness k1) is a distance a ahead of G and the rear one (k2)
    a distance b behind it; the wheels impose the displacements y1(t) and y2(t). The seat with its
    passenger (mass m2) rests on a spring k3 a distance c ahead of G. x1 is the vertical
    displacement of G, θ the small rotation of the body (positive when the front rises) and x2
    the displacement of the seat.
parameters:
  m1: {latex: m_1, es: masa de la carrocería, en: mass of the body}
  m2: {latex: m_2, es: masa del asiento y el pasajero, en: mass of the seat and passenger}
  I: {latex: I, es: momento de inercia centroidal de la carrocería, en: centroidal moment of inertia of the body}
  k1: {latex: k_1, es: rigidez de la suspensión delantera, en: front suspension stiffness}
  k2: {latex: k_2, es: rigidez de la suspensión trasera, en: rear suspension stiffness}
  k3: {latex: k_3, es: rigidez del asiento, en: seat stiffness}
  a: {latex: a, es: distancia de G al eje delantero, en: distance from G to the front axle}
  b: {latex: b, es: distancia de G al eje trasero, en: distance from G to the rear axle}
  c: {latex: c, es: distancia de G al asiento, en: distance from G to the seat}
coordinates:
  x1: {latex: x_1, es: desplazamiento vertical de G, en: vertical displacement of G}
  theta: {latex: \theta, es: giro de la carrocería, en: rotation of the body}
  x2: {latex: x_2, es: desplazamiento del asiento, en: displacement of the seat}
inputs:
  y1: {latex: y_1, es: desplazamiento de la rueda delantera, en: front wheel displacement}
  y2: {latex: y_2, es: desplazamiento de la rueda trasera, en: rear wheel displacement}
bodies:
  car:
    mass: m1
    inertia: I
    position: [0, x1]
    angle: theta
    shape: {type: bar}
    es: carrocería
    en: vehicle body
  seat: {mass: m2, block: {coordinate: x2, at: [c, 1], axis: [0, 1], surface: N_2}, es: asiento, en: seat}
points:
  A: {body: car, at: [a, 0]}        # front suspension, a ahead of G
  B: {body: car, at: [-b, 0]}       # rear suspension, b behind G
  C: {body: car, at: [c, 0]}        # seat mount, c ahead of G
  wheel1: {at: [a, -1], moves: [0, y1(t)]}
  wheel2: {at: [-b, -1], moves: [0, y2(t)]}
springs:
  k1: {between: [wheel1, A], stiffness: k1}
  k2: {between: [wheel2, B], stiffness: k2}
  k3: {between: [C, seat], stiffness: k3}
joints:
  # The body is taken to move only up and down and to pitch: a guide holds it horizontally.
  H: {type: guide, body: car, at: car, normal: [1, 0]}
drawing:
  values: {a: 1.4, b: 1.6, c: 0.6}
