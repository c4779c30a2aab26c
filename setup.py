"""The packages: ours, and the grammar folders of lexicon/ installed as ``dsttr_lexicon``
(data; ``lexicon`` is another project's name on PyPI). Everything else is in pyproject.toml."""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["ttr*", "ds_grammar*", "grounding*", "tutoring*"])
    + ["dsttr_lexicon"],
    package_dir={"dsttr_lexicon": "lexicon"},
)
