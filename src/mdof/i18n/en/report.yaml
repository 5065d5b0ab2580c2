# The words of the shared narration (src/mdof/report/narration.py), by name. Each text is a
# str.format template: {name} is a value the narration fills in, a literal brace is {{ or }}.
# The same keys in every language (tests/test_i18n.py).

# -- numbering (mdof.report.numbering): a figure's caption starts with its number
figure_label: 'Figure {n}.'

# -- the model
schematic_caption: '{title}: sketch at the equilibrium position.'
parameters_heading: '**Parameters** of the sketch (Figure {figure})'
coordinates_heading: '**Generalized coordinates** (measured from static equilibrium)'
head_symbol: 'symbol'
head_meaning: 'meaning'
head_unit: 'SI unit'
head_coordinate: 'coordinate'

# -- free-body diagrams
fbd_caption: 'Free-body diagrams at an arbitrary instant: external forces (reactions in another colour) and, for rigid bodies, the effective forces.'
kind_spring: 'spring'
kind_damper: 'damper'
kind_weight: 'weight'
kind_applied: 'applied force'
kind_moment: 'applied couple'
kind_reaction: 'reaction'
forces_intro: 'Forces on the body, as in Figure {figure} (the arrow is the sense when the magnitude is positive; a stretched spring pulls each end towards the other):'
forces_intro_again: 'Forces on the body (Figure {figure}):'
head_force: 'force'
head_magnitude: 'magnitude'
head_sense: 'sense'
pivot_note: 'Since the rod turns about the fixed pin ${pivot}$, moments are taken about it: the pin reactions drop out and, by the parallel-axis theorem, $I_{{{pivot}}} = I_G + m d^2$, with $d$ the distance from $G$ to ${pivot}$.'
reactions_heading: 'Eliminating the reactions'
reactions_intro: 'Each reaction is solved from the simplest equation that holds it and put into the others:'
head_reaction: 'reaction'
head_from_equation: 'from the equation'
head_value: 'value'
reactions_values: 'Their values:'
equations_intro: 'Substituting the reactions into {balances} leaves the equations of motion, one per coordinate:'
matrix_form_linear: 'Equations {equations} are linear already; in matrix form{note}:'
matrix_form_linearised: 'Equations {equations} in matrix form{note}:'
fbd_not_symmetric: '(the matrices are not symmetric: each free-body equation is a combination of Lagrange''s, see the agreement of the two methods)'

# -- Lagrange's equations
pivot_inertia_intro: 'The rod turns about the fixed pin ${pivot}$. Its moment of inertia about ${pivot}$, by the parallel-axis theorem ($d$ is the distance from $G$ to ${pivot}$):'
energies_with_dissipation: 'Kinetic energy, potential energy (from equilibrium) and dissipation function at an arbitrary instant:'
energies_without_dissipation: 'Kinetic energy and potential energy (from equilibrium) at an arbitrary instant; with no dampers there is no dissipation function:'
lagrangian_intro: 'The Lagrangian is $\mathcal{{L}} = T - V${note}. Lagrange''s equation for each coordinate $q_i$ is'
lagrangian_not_length: ' (a script letter, not to be confused with the length $L$)'
generalized_forces_note: 'where $Q_i$ is the generalized force of the forces that do not derive from {functions}: their virtual work per unit $\delta q_i$.'
from_potential: '$V$'
from_potential_or_dissipation: '$V$ or $D$'
coordinate_title: '**Coordinate** ${coordinate}$: the terms of {general} and the equation they give'
lagrange_symmetric: '(symmetric matrices)'
equivalent_shaft: '**Equivalent shaft.** Referred to the shaft that turns by the coordinate ${coordinate}$ (that of {gear}), the gear pair is one disk on one shaft: the one-coordinate mass matrix is the equivalent inertia and the stiffness matrix the equivalent stiffness. The inertia and the stiffness of the other shaft ({other}) enter multiplied by the square of the gear ratio ${ratio}$: that shaft turns ${ratio}$ times as far, and its kinetic and potential energies grow with the square of its angle.'

# -- agreement of the two routes (check_*: the engine's names of its checks, translated)
check_numeric: 'same accelerations at test state {n} (positions and velocities chosen at random)'
check_expand: 'same equations, term by term, for every state ($\mathbf{{R}} = \mathbf{{I}}$)'
check_combination: 'each free-body equation is a combination of the Lagrange ones: same accelerations for every state'
agreement_heading: 'Agreement of the two methods'
agreement_intro: 'Both methods give the same accelerations for every state (positions and velocities) of the system. This is checked first at particular states, then exactly:'
head_check: 'check'
identity_note: 'Each free-body equation is exactly the Lagrange equation of its coordinate. Written as $\mathbf{{M}}_\text{{FBD}} = \mathbf{{R}}\,\mathbf{{M}}_\text{{Lag}}$, the matrix relating them is $\mathbf{{R}} = \mathbf{{I}}$.'
combination_note: 'The free-body equations are combinations of Lagrange''s, $\mathbf{{M}}_\text{{FBD}} = \mathbf{{R}}\,\mathbf{{M}}_\text{{Lag}}$ with $\mathbf{{R}}$ invertible: they give the same accelerations. At equilibrium:'

small_angles: 'For small motions about the equilibrium, $\sin\theta \approx \theta$ and $\cos\theta \approx 1${differences} are substituted in {equations}, and products of small quantities (coordinates and velocities, such as $\dot\theta^2$ or $\theta\,\ddot x$) are dropped. The linear equations are left:'
angle_differences: ' (for differences of angles too)'
small_motions: 'For small motions, products of small quantities (coordinates and velocities) are dropped from {equations}. The linear equations are left:'
pivot_energy: 'Its kinetic energy is $\tfrac12 I_{{{pivot}}}\dot\theta^2$, with $I_{{{pivot}}}$ from {equation}.'

# -- results
values_intro: 'Numeric values used (SI):'
head_parameter: 'parameter'
characteristic_equation: 'Characteristic equation $\det(\mathbf{{K}} - \omega^2 \mathbf{{M}}) = 0$:'
head_mode: 'mode'
modes_intro: 'Natural frequencies and mode shapes (largest entry = 1), drawn in Figure {figure}:'
modes_caption: 'Mode shapes.'
legend_modal: 'modal superposition'
legend_numeric: 'numerical integration'
free_response_caption: 'Free vibration from ${initial}$ and zero velocities: modal superposition (line) and numerical integration (markers); largest difference {difference}.'
forced_note: 'Harmonic force added for this figure: $F_0 \cos \omega t$ with $F_0 = 1$ {unit} on {coordinate}.'
frequency_response_caption: 'Frequency response (steady-state amplitudes, no damping). {note}'
# with dampers (C ≠ 0): the damped equations, from the state-space form
head_damping_ratio: '$\zeta$'
head_damped_frequency: '$\omega_d$ (rad/s)'
overdamped: 'overdamped'
critically_damped: 'critically damped'
modes_intro_damped: 'Natural frequencies $\omega$ and mode shapes (largest entry = 1) of the undamped system, drawn in Figure {figure}, with the damping ratio $\zeta$ and the damped natural frequency $\omega_d$ of each mode:'
state_space_intro: 'With damping, $\zeta$ and $\omega_d$ come from the eigenvalues $\lambda$ of the state-space form, with $\mathbf{{y}} = (\mathbf{{q}}, \dot{{\mathbf{{q}}}})$:'
damping_note: 'Each mode has two eigenvalues, $\lambda = -\zeta\omega \pm i\,\omega\sqrt{{1-\zeta^2}}$. In free vibration a mode with $\zeta < 1$ oscillates at its damped natural frequency $\omega_d = \omega\sqrt{{1-\zeta^2}}$ while its amplitude decays as $e^{{-\zeta\omega t}}$; with $\zeta > 1$ (overdamped: two real eigenvalues) or $\zeta = 1$ (critically damped) it returns to equilibrium without oscillating.'
nonproportional_note: 'The damping is not proportional ($\mathbf{{C}}\mathbf{{M}}^{{-1}}\mathbf{{K}} \ne \mathbf{{K}}\mathbf{{M}}^{{-1}}\mathbf{{C}}$): the damped modes are complex, and the $\omega = |\lambda|$ of each differs somewhat from the undamped frequency in the table.'
modes_caption_damped: 'Mode shapes of the undamped system.'
legend_modal_damped: 'complex modes'
free_response_caption_damped: 'Damped free vibration from ${initial}$ and zero velocities: superposition of the complex modes of the state-space form (line) and numerical integration (markers); largest difference {difference}.'
frequency_response_caption_damped: 'Frequency response (steady-state amplitudes, with the damping $\mathbf{{C}}$). {note}'

# -- printed versus derived
status_equal: 'matches'
status_multiple: 'matches (multiple {factor})'
status_combination: 'combination of rows'
status_differs: 'differs'
head_equation: 'equation'
head_printed: 'printed in the chapter'
head_derived: 'derived in this report'
head_result: 'result'
printed_heading: 'Printed versus derived'
printed_intro: 'Each result the chapter prints, next to the one derived here (equations are compared as "left side − right side", allowing a constant factor):'

# -- influence coefficients
influence_note: 'The stiffness matrix from influence coefficients is identical to Lagrange''s (and to the free-body one), and $\mathbf{{A}}\mathbf{{K}} = \mathbf{{I}}$: checked when this page is built.'
