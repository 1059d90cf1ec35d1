# flehi
? imdocalibrate --.md's cam@eras: formc = R X_rrigi