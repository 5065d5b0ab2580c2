name: English
order: 2
site_name: Modeling of n-degree-of-freedom systems
site_description: Equations of motion of lumped systems by free-body diagrams and by Lagrange's equations
decimal: "."   # the decimal mark of every number the report writes
# Words of one letter: a description's "a" or "y" is a word, never written as the symbol a or y.
# Not "I": a model's description speaks of a system, not of its writer, and its I is the inertia
# (as in Spanish, where the page writes it as math too: both pages hold the same formulas).
one_letter_words: "a A"
