"""File formats of measured data: numeric CSV tables (:mod:`csv_table`), RPC-III time
histories (:mod:`rpc3`), one channel of any signal file chosen by extension
(:mod:`signal_file`).

May import: :mod:`models.config`, :mod:`models.runtime`; not :mod:`models.fe` or
:mod:`models.signal` (independent siblings).
"""
