// a folder no module declares
