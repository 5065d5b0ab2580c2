# The default language: the site's root. `order` sets the place in the language switcher.
name: Español
order: 1
site_name: Modelación de sistemas de n grados de libertad
site_description: Ecuaciones de movimiento de sistemas discretos por diagramas de cuerpo libre y por Lagrange
decimal: ","   # the decimal mark of every number the report writes
# Words of one letter: a description's "a" or "y" is a word, never written as the symbol a or y
one_letter_words: "a e o u y A E O U Y"
