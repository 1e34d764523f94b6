<?xml version='1.0' encoding='US-ASCII' ?>
<LWPR nIn='1' nOut='1' kernel='Gaussian'>
	<integer name='n_data'> 5 </integer>
	<vector name='mean_x' length='1'>
	 0.20000000000000001
	</vector>
	<vector name='var_x' length='1'>
	 0.003281249999999999
	</vector>
	<integer name='diag_only'> 1 </integer>
	<integer name='update_D'> 1 </integer>
	<integer name='meta'> 0 </integer>
	<scalar name='meta_rate'> 250 </scalar>
	<scalar name='penalty'> 9.9999999999999995e-07 </scalar>
	<matrix name='init_alpha' rows='1' columns='1'>
	 50
	</matrix>
	<vector name='norm_in' length='1'>
	 1
	</vector>
	<vector name='norm_out' length='1'>
	 1
	</vector>
	<matrix name='init_D' rows='1' columns='1'>
	 25
	</matrix>
	<matrix name='init_M' rows='1' columns='1'>
	 5
	</matrix>
	<scalar name='w_gen'> 0.10000000000000001 </scalar>
	<scalar name='w_prune'> 1 </scalar>
	<scalar name='init_lambda'> 0.999 </scalar>
	<scalar name='final_lambda'> 0.99999000000000005 </scalar>
	<scalar name='tau_lambda'> 0.99990000000000001 </scalar>
	<scalar name='init_S2'> 1e-10 </scalar>
	<scalar name='add_threshold'> 0.5 </scalar>
	<SubModel out_dim='0' numRFS='1'>
		<integer name='n_pruned'> 0 </integer>
		<ReceptiveField nReg='1'>
			<matrix name='D' rows='1' columns='1'>
			 25
			</matrix>
			<matrix name='M' rows='1' columns='1'>
			 5
			</matrix>
			<matrix name='alpha' rows='1' columns='1'>
			 50
			</matrix>
			<scalar name='beta0'> 0.73108250786921514 </scalar>
			<vector name='beta' length='1'>
			 1.9999999664477619
			</vector>
			<vector name='c' length='1'>
			 0.10000000000000001
			</vector>
			<matrix name='SXresYres' rows='1' columns='1'>
			 0.01189957355495332
			</matrix>
			<vector name='SSs2' length='1'>
			 0.0059433260770568467
			</vector>
			<vector name='SSYres' length='1'>
			 0.011886651954701802
			</vector>
			<matrix name='SSXres' rows='1' columns='1'>
			 0.0059433259774561865
			</matrix>
			<matrix name='U' rows='1' columns='1'>
			 0.99999999999999989
			</matrix>
			<matrix name='P' rows='1' columns='1'>
			 0.99999998324159589
			</matrix>
			<vector name='H' length='1'>
			 0
			</vector>
			<vector name='r' length='1'>
			 0
			</vector>
			<matrix name='h' rows='1' columns='1'>
			 0
			</matrix>
			<matrix name='b' rows='1' columns='1'>
			 3.9120230054301461
			</matrix>
			<vector name='sum_w' length='1'>
			 3.2082749776018638
			</vector>
			<vector name='sum_e_cv2' length='1'>
			 0
			</vector>
			<scalar name='sum_e2'> 0 </scalar>
			<scalar name='SSp'> 1.2798419428322783 </scalar>
			<vector name='n_data' length='1'>
			 3.9940053833085827
			</vector>
			<integer name='trustworthy'> 1 </integer>
			<vector name='lambda' length='1'>
			 0.99900039594060397
			</vector>
			<vector name='mean_x' length='1'>
			 0.21554125393150306
			</vector>
			<vector name='var_x' length='1'>
			 0.0018524989344581469
			</vector>
			<scalar name='w'> 0.75483960198900735 </scalar>
			<vector name='s' length='1'>
			 0.034458746068496936
			</vector>
		</ReceptiveField>
	</SubModel>
</LWPR>
