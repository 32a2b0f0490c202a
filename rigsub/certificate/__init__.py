"""The producer's writer of the certificate model (rigsub.kernel.model): definitions, proofs, files, binding."""

from rigsub.certificate.binding import bind_to_scheme
from rigsub.certificate.definition import scheme_definition
from rigsub.certificate.files import MAX_FILENAME, certificate_filename, write_certificate
from rigsub.certificate.writer import build_certificate

__all__ = [
    "MAX_FILENAME",
    "bind_to_scheme",
    "build_certificate",
    "certificate_filename",
    "scheme_definition",
    "write_certificate",
]
