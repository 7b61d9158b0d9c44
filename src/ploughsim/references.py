"""The publications each law of a run rests on, so that a result names those it used.

A run stamps the references of its soil law (keyed by ``soil.model``) and of its towline
(keyed by ``towline.kind``) into its results (``attrs["references"]``, joined by ``"; "``);
the report lists the same texts. docs/references.md says, in our words, what each
publication gives the model and how far the code follows it.

No text may hold a semicolon: the stamp is split on them.
"""

from __future__ import annotations

CATHIE_WINTGENS_2001 = (
    "Cathie, D. N. and Wintgens, J.-F. (2001), Pipeline trenching using plows: performance "
    "and geotechnical hazards, Offshore Technology Conference, OTC 13143"
)
COYNE_LEWIS_1999 = (
    "Coyne and Lewis (1999), plough force in saturated dilating sand, Oceans '99 MTS/IEEE "
    "conference proceedings (the rate term's mechanism)"
)
MIEDEMA_CAVITATION = (
    "Miedema, S. A., The Delft Sand, Clay and Rock Cutting Model, IOS Press, chapter 6 "
    "(saturated sand cutting: the cavitation limit of the rate term)"
)
REECE_1964 = (
    "Reece, A. R. (1964), The fundamental equation of earth-moving mechanics, Proceedings "
    "of the Institution of Mechanical Engineers 179(3F)"
)
HETTIARATCHI_WITNEY_REECE_1966 = (
    "Hettiaratchi, D. R. P., Witney, B. D. and Reece, A. R. (1966), The calculation of "
    "passive pressure in two-dimensional soil failure, Journal of Agricultural Engineering "
    "Research 11(2)"
)
MCKYES_ALI_1977 = (
    "McKyes, E. and Ali, O. S. (1977), The cutting of soil by narrow blades, Journal of "
    "Terramechanics 14(2)"
)
MCKYES_1985 = "McKyes, E. (1985), Soil Cutting and Tillage, Elsevier"
GODWIN_SPOOR_1977 = (
    "Godwin, R. J. and Spoor, G. (1977), Soil failure with narrow tines, Journal of "
    "Agricultural Engineering Research 22(3)"
)
GODWIN_ODOGHERTY_2007 = (
    "Godwin, R. J. and O'Dogherty, M. J. (2007), Integrated soil tillage force prediction "
    "models, Journal of Terramechanics 44(1)"
)
IRVINE_1981 = "Irvine, H. M. (1981), Cable Structures, MIT Press (elastic catenary)"
MOORPY_2021 = (
    "Hall, M., Housner, S., Sirnivas, S. and Wilson, S. (2021), MoorPy: Quasi-Static "
    "Mooring Analysis in Python, NREL, doi:10.11578/dc.20210726.1"
)
HALL_GOUPEE_2015 = (
    "Hall, M. and Goupee, A. (2015), Validation of a lumped-mass mooring line model with "
    "DeepCwind semisubmersible model test data, Ocean Engineering 104 (MoorDyn)"
)

#: Soil law (``soil.model``) -> the publications its force law comes from.
SOIL_MODEL_REFERENCES: dict[str, tuple[str, ...]] = {
    # the static and rate terms' form, and the rate term's drainage and cavitation limits
    "sand_cathie_wintgens": (CATHIE_WINTGENS_2001, COYNE_LEWIS_1999, MIEDEMA_CAVITATION),
    # the clay lump G_c s_u D^2 is the cohesive form of the same empirical model
    "clay_undrained": (CATHIE_WINTGENS_2001,),
    # passive wedge failure per strip, with the narrow-tine side crescents; its optional
    # saturated-sand rate term is the calibrated model's
    "wedge_mechanics": (
        REECE_1964,
        HETTIARATCHI_WITNEY_REECE_1966,
        MCKYES_ALI_1977,
        MCKYES_1985,
        GODWIN_SPOOR_1977,
        GODWIN_ODOGHERTY_2007,
        MIEDEMA_CAVITATION,
    ),
}

#: Towline kind (``towline.kind``) -> the publications its line model comes from.
TOWLINE_REFERENCES: dict[str, tuple[str, ...]] = {
    "rigid": (),  # a stiff straight spring: no publication
    "elastic": (),  # a straight Kelvin-Voigt spring
    "catenary": (IRVINE_1981, MOORPY_2021),
    # MoorDyn's lumped-mass line, started from the MoorPy catenary
    "dynamic": (HALL_GOUPEE_2015, MOORPY_2021),
}

#: Where the references are described, for a reader of the results.
DOCUMENT = "docs/references.md of the ploughsim repository"


def references_for(soil_model: str, towline_kind: str) -> tuple[str, ...]:
    """The publications behind a run with this soil law and towline, without repeats.

    Parameters
    ----------
    soil_model
        ``soil.model`` of the deck.
    towline_kind
        ``towline.kind`` of the deck.

    Returns
    -------
    tuple of str
        Citations in the order soil law, towline, then :data:`DOCUMENT`; an unknown key
        adds none.
    """
    cited = [
        *SOIL_MODEL_REFERENCES.get(soil_model, ()),
        *TOWLINE_REFERENCES.get(towline_kind, ()),
        DOCUMENT,
    ]
    return tuple(dict.fromkeys(cited))


def references_text(soil_model: str, towline_kind: str) -> str:
    """:func:`references_for` joined by ``"; "``: the ``references`` attribute of a run."""
    return "; ".join(references_for(soil_model, towline_kind))


# Published full-scale figures the example decks are checked against (tests/test_examples.py;
# described in docs/references.md#field-data). Vendor and abstract figures: orders of
# magnitude for a class of plough, not test records of ours.

#: Baxter and Mueser (1971): a 15 t cable plough, burial up to 0.6 m at 1 km/h.
BAXTER_MUESER_1971 = (
    "Baxter and Mueser (1971), cable plough sea trials, IEEE Transactions on Communication "
    "Technology, doi:10.1109/TCOM.1971.1090756 (15 t plough, up to 0.6 m, 1 km/h: typical "
    "pull 15 000 kgf, 147 kN, peaks 47 000 kgf, 461 kN)"
)
#: Its typical pull at 0.6 m and 1 km/h [N] (15 000 kgf).
BAXTER_MUESER_TYPICAL_PULL = 15_000 * 9.80665
#: Its peak pull [N] (47 000 kgf).
BAXTER_MUESER_PEAK_PULL = 47_000 * 9.80665

#: Offshore Equipment Solutions: the pull of pipeline ploughs of 130-250 t in sands, soft
#: silts and clays up to about 5 kPa, at up to 1.5-1.7 m and 15 m/min.
OES_PIPELINE_PLOUGHS = (
    "Offshore Equipment Solutions, Trenching considerations - pipelines, "
    "http://oes.net.au/optc_pipelines.shtml (ploughs of 130-250 t pull 80-220 t)"
)
#: The pull range of those ploughs [N] (80 and 220 tonne-force).
OES_PIPELINE_PULL_RANGE = (80_000 * 9.80665, 220_000 * 9.80665)
