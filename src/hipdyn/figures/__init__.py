"""Figures: the style (:mod:`.style`), the article's figures (:mod:`.article`), the
parameter studies' figures (:mod:`.studies`), the spatial model's and wear's (:mod:`.wear`)
and the worn cup's (:mod:`.worn_cup`).  The notebooks call these and save with
:func:`.style.save_figure`."""
