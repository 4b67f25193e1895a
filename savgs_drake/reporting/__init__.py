"""Reporting: tables, figures and markdown, and the atomic writers."""
