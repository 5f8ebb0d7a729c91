"""Match orchestration: start, supervise, record and report a whole roboroos match."""
