"""Pictures stage: schematic layout, every plot and the HTML report; the only code that
imports matplotlib.

May import: hydronet.design and every stage below it."""
