"""The exception every failed call of the client raises."""

import grpc


class RoboemuError(Exception):
    """A call the server (or the channel) failed.

    code is the gRPC status code's name ("NOT_FOUND", "INVALID_ARGUMENT",
    "UNAUTHENTICATED", ...) and message the server's message, which names
    the bad field.
    """

    def __init__(self, code, message):
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message

    @classmethod
    def from_rpc_error(cls, error):
        """The RoboemuError of a grpc.RpcError."""
        code = error.code() if hasattr(error, "code") else None
        details = error.details() if hasattr(error, "details") else None
        name = code.name if isinstance(code, grpc.StatusCode) else "UNKNOWN"
        return cls(name, details or str(error))
