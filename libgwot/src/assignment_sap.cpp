// assignment_sap (in progress)
