"""Make the tests' helper modules importable (tests/ holds asp_cases.py)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
